#include "react/dds/events.hpp"

namespace react::dds {

std::string_view to_string(EventKind kind) {
  switch (kind) {
    case EventKind::kMatched:
      return "matched";
    case EventKind::kDeadlineMissed:
      return "deadline missed";
    case EventKind::kLivelinessChanged:
      return "liveliness changed";
    case EventKind::kLivelinessLost:
      return "liveliness lost";
    case EventKind::kIncompatibleQos:
      return "incompatible QoS";
    case EventKind::kSampleLost:
      return "sample lost";
  }
  return "unknown event";
}

}  // namespace react::dds
