#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <utility>
#include <vector>

#include "react/core/time.hpp"
#include "react/dds/events.hpp"
#include "react/dds/participant.hpp"
#include "react/dds/robot_filter.hpp"
#include "react/dds/topics.hpp"
#include "react/dds/validation.hpp"

namespace react::dds {

struct SubscriberStatistics {
  std::uint64_t accepted = 0;
  RejectionCounts rejected;
  std::int32_t matched_writers = 0;
  std::int32_t alive_writers = 0;
  std::uint32_t deadline_missed = 0;
  std::uint32_t samples_lost = 0;
};

// Reads one topic with the topic's QoS (topics.hpp). Every incoming sample is converted to the
// domain type and validated (conversion.hpp, SequenceGate); a rejected one is counted per
// reason, logged at a limited rate, and never reaches the cache or the callback. Accepted
// samples go into a latest-sample-per-key cache (unkeyed topics: one entry) and to the
// optional callback. Thread-safe. The participant must outlive the subscriber.
template <class Topic>
class Subscriber {
 public:
  using Sample = typename Topic::Sample;

  struct Options {
    // Robot ids accepted; samples naming others are rejected (kUnknownRobot).
    RobotRoster roster = RobotRoster::any();
    // Called on Fast DDS's listener thread with each accepted sample; keep it short.
    std::function<void(const Sample&)> on_sample;
    // Called on Fast DDS's listener thread with status events.
    std::function<void(const EndpointEvent&)> on_event;
    // At most one log line per rejection reason per interval.
    TimeNs rejection_log_interval = kNanosecondsPerSecond;
    // Only these samples are delivered (keyed per-robot topics; see robot_filter.hpp). Samples
    // the filter drops are neither accepted nor rejected: they never arrive.
    std::optional<RobotFilter> filter;
    // Request the topic's deadline and liveliness lease (TopicQos) from its writers, and report
    // their misses as events. Fast DDS restarts a timer on every sample for each, so a reader of
    // many writers at a high rate that does not use those events (an agent reading every other
    // agent's plans) turns this off; writers still offer both. Default true.
    bool watch_writers = true;

    static Options for_roster(RobotRoster roster, std::optional<RobotFilter> filter = {}) {
      Options options;
      options.roster = std::move(roster);
      options.filter = filter;
      return options;
    }
  };

  explicit Subscriber(Participant& participant) : Subscriber(participant, Options{}) {}
  Subscriber(Participant& participant, Options options);  // throws DdsError
  ~Subscriber();
  Subscriber(const Subscriber&) = delete;
  Subscriber& operator=(const Subscriber&) = delete;

  // The latest accepted sample for `key` (unkeyed topics: key 0), if any.
  std::optional<Sample> latest(RobotId key = 0) const;
  // Same, assigned into `out` so that a loop can reuse its storage; returns false if none.
  bool latest(RobotId key, Sample& out) const;
  // The latest accepted sample of every key, ordered by key.
  std::vector<Sample> latest_per_key() const;
  // Same, assigned into `out` (resized to the number of keys), so that a loop that calls it
  // every cycle reuses its storage instead of allocating.
  void latest_per_key(std::vector<Sample>& out) const;

  SubscriberStatistics statistics() const;

  // Blocks until at least `count` writers are matched or `timeout` passes. For start-up and
  // tests; never call it from a control loop.
  bool wait_for_writers(int count, std::chrono::milliseconds timeout) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace react::dds
