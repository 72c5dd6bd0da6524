#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include "react/core/ids.hpp"
#include "react/core/time.hpp"

namespace react {

// What an agent is doing (topic react/agent_status). Values match idl/agent_status.idl.
enum class AgentMode : std::uint8_t {
  kStarting = 0,
  kIdle = 1,
  kFollowing = 2,
  kBraking = 3,
  kFault = 4,
  kStopped = 5,
};
constexpr int kAgentModeCount = 6;

std::string_view to_string(AgentMode mode);

// Bits of AgentStatus::faults. Values match idl/agent_status.idl.
enum AgentFault : std::uint32_t {
  kFaultDrive = 1U << 0,
  kFaultHeartbeatLost = 1U << 1,
  kFaultCanBusOff = 1U << 2,
  kFaultStateStale = 1U << 3,
  kFaultPlannerFailed = 1U << 4,
  kFaultControlOverrun = 1U << 5,
};
constexpr std::uint32_t kAllAgentFaults = (1U << 6) - 1;

struct AgentStatus {
  static constexpr std::size_t kMaxDetailLength = 255;

  RobotId robot_id = 0;
  std::uint64_t seq = 0;
  TimeNs stamp = 0;
  AgentMode mode = AgentMode::kStarting;
  std::uint32_t faults = 0;  // AgentFault bits
  std::uint32_t formation_id = 0;
  std::uint64_t trajectory_seq = 0;
  double plan_time_ms = 0.0;
  std::uint32_t iterations = 0;
  bool aeb_active = false;
  std::uint64_t planning_cycles = 0;   // since the agent started
  std::uint64_t safety_fallbacks = 0;  // of them, not the optimised plan; <= planning_cycles
  std::string detail;

  bool operator==(const AgentStatus&) const = default;
};

}  // namespace react
