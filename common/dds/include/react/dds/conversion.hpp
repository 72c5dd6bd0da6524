#pragma once

#include <react/msg/agent_status.h>
#include <react/msg/formation.h>
#include <react/msg/map.h>
#include <react/msg/obstacles.h>
#include <react/msg/robot_state.h>
#include <react/msg/scan.h>
#include <react/msg/trajectory.h>

#include <optional>

#include "react/dds/topics.hpp"
#include "react/dds/validation.hpp"

// Conversion between the IDL types (react::msg, generated) and the domain types (react/core).
// It happens only in this library. For each message:
//   to_msg(domain, msg)     fills the IDL type from the domain type;
//   check(msg, roster)      applies every validation rule, returns the first failure;
//   from_msg(msg, domain)   fills the domain type; only call it on a message that passed check.
// Outgoing samples are checked too, so nothing invalid is ever written.
// The rules (documented in docs/messages.md):
//   - every floating-point field is finite (scan ranges may be +infinity: no return);
//   - sizes fit together and stay within the IDL bounds;
//   - robot ids are in the roster, and not repeated within one sample;
//   - durations and time steps are > 0; ranges, radii and resolutions are in range;
//   - enum values and fault bits are known.
// Sequence numbers are checked by SequenceGate, which needs the writer's identity.
namespace react::dds {

// The IDL type that carries a topic's samples.
template <class Topic>
struct MessageOf;
template <>
struct MessageOf<FormationTopic> {
  using type = msg::Formation;
};
template <>
struct MessageOf<TrajectoryTopic> {
  using type = msg::Trajectory;
};
template <>
struct MessageOf<RobotStateTopic> {
  using type = msg::RobotState;
};
template <>
struct MessageOf<ScanTopic> {
  using type = msg::LaserScan;
};
template <>
struct MessageOf<ObstaclesTopic> {
  using type = msg::TrackedObstacles;
};
template <>
struct MessageOf<MapTopic> {
  using type = msg::OccupancyGrid;
};
template <>
struct MessageOf<AgentStatusTopic> {
  using type = msg::AgentStatus;
};
template <class Topic>
using MessageOf_t = typename MessageOf<Topic>::type;

void to_msg(const Formation& in, msg::Formation& out);
std::optional<Rejection> check(const msg::Formation& in, const RobotRoster& roster);
void from_msg(const msg::Formation& in, Formation& out);

void to_msg(const PlannedTrajectory& in, msg::Trajectory& out);
std::optional<Rejection> check(const msg::Trajectory& in, const RobotRoster& roster);
void from_msg(const msg::Trajectory& in, PlannedTrajectory& out);

void to_msg(const RobotState& in, msg::RobotState& out);
std::optional<Rejection> check(const msg::RobotState& in, const RobotRoster& roster);
void from_msg(const msg::RobotState& in, RobotState& out);

void to_msg(const LaserScan& in, msg::LaserScan& out);
std::optional<Rejection> check(const msg::LaserScan& in, const RobotRoster& roster);
void from_msg(const msg::LaserScan& in, LaserScan& out);

void to_msg(const TrackedObstacles& in, msg::TrackedObstacles& out);
std::optional<Rejection> check(const msg::TrackedObstacles& in, const RobotRoster& roster);
void from_msg(const msg::TrackedObstacles& in, TrackedObstacles& out);

void to_msg(const OccupancyGrid& in, msg::OccupancyGrid& out);
std::optional<Rejection> check(const msg::OccupancyGrid& in, const RobotRoster& roster);
void from_msg(const msg::OccupancyGrid& in, OccupancyGrid& out);

// AgentStatus::detail longer than AgentStatus::kMaxDetailLength is truncated.
void to_msg(const AgentStatus& in, msg::AgentStatus& out);
std::optional<Rejection> check(const msg::AgentStatus& in, const RobotRoster& roster);
void from_msg(const msg::AgentStatus& in, AgentStatus& out);

// check() then from_msg(): the one call a receiver makes.
template <class Msg, class Sample>
std::optional<Rejection> convert_checked(const Msg& in, const RobotRoster& roster, Sample& out) {
  if (auto rejection = check(in, roster)) return rejection;
  from_msg(in, out);
  return std::nullopt;
}

}  // namespace react::dds
