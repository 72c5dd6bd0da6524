#include "react/core/agent_status.hpp"

namespace react {

std::string_view to_string(AgentMode mode) {
  switch (mode) {
    case AgentMode::kStarting:
      return "starting";
    case AgentMode::kIdle:
      return "idle";
    case AgentMode::kFollowing:
      return "following";
    case AgentMode::kBraking:
      return "braking";
    case AgentMode::kFault:
      return "fault";
    case AgentMode::kStopped:
      return "stopped";
  }
  return "invalid";
}

}  // namespace react
