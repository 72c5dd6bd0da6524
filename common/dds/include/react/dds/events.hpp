#pragma once

#include <cstdint>
#include <string_view>
#include <vector>

#include "react/core/ids.hpp"

namespace react::dds {

// A status change of a publisher or subscriber, surfaced from Fast DDS's listener thread.
enum class EventKind : std::uint8_t {
  kMatched,            // the number of matched remote endpoints changed (count, change)
  kDeadlineMissed,     // a reader got no sample of an instance within the topic's deadline,
                       // or a writer did not write one (robot_ids: the instance, when known)
  kLivelinessChanged,  // reader side: writers became alive or not alive (count: alive writers;
                       // robot_ids: every key the writer concerned has written)
  kLivelinessLost,     // writer side: this writer failed to assert its liveliness in time
  kIncompatibleQos,    // a remote endpoint's QoS does not match the topic's
  kSampleLost,         // a reader lost samples (best-effort gaps or deserialisation failures)
};

std::string_view to_string(EventKind kind);

struct EndpointEvent {
  EventKind kind;
  std::string_view topic;
  std::vector<RobotId> robot_ids;  // the keys concerned, when known
  std::int32_t count = 0;          // current count (matched or alive endpoints)
  std::int32_t change = 0;         // change of `count` since the previous event
  std::uint32_t total = 0;         // cumulative count of this kind of event
};

}  // namespace react::dds
