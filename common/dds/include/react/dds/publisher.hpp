#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>

#include "react/dds/events.hpp"
#include "react/dds/participant.hpp"
#include "react/dds/topics.hpp"
#include "react/dds/validation.hpp"

namespace react::dds {

struct PublisherStatistics {
  std::uint64_t published = 0;
  RejectionCounts refused;           // samples that failed validation and were not written
  std::uint64_t write_failures = 0;  // valid samples Fast DDS failed to write (logged)
  std::int32_t matched_readers = 0;
  std::uint32_t deadline_missed = 0;
  std::uint32_t liveliness_lost = 0;
};

// Writes one topic's samples with the topic's QoS (topics.hpp). Every sample is validated with
// the same rules a reader applies (conversion.hpp) and refused if invalid, so nothing invalid
// goes on the wire. Thread-safe. The participant must outlive the publisher.
template <class Topic>
class Publisher {
 public:
  using Sample = typename Topic::Sample;

  struct Options {
    // Robot ids that may appear in samples; default: any.
    RobotRoster roster = RobotRoster::any();
    // Called on Fast DDS's listener thread; keep it short, never block.
    std::function<void(const EndpointEvent&)> on_event;
  };

  explicit Publisher(Participant& participant) : Publisher(participant, Options{}) {}
  Publisher(Participant& participant, Options options);  // throws DdsError
  ~Publisher();
  Publisher(const Publisher&) = delete;
  Publisher& operator=(const Publisher&) = delete;

  // Validates and writes; returns the rejection if the sample was refused. A sequence number
  // (Topic::sequence) not above the previous one for the same key is refused too.
  std::optional<Rejection> publish(const Sample& sample);

  // Blocks until at least `count` readers are matched or `timeout` passes; returns whether
  // they are. For start-up and tests; never call it from a control loop.
  bool wait_for_readers(int count, std::chrono::milliseconds timeout) const;

  PublisherStatistics statistics() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace react::dds
