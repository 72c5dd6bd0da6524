#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "react/core/agent_status.hpp"
#include "react/core/formation.hpp"
#include "react/core/obstacles.hpp"
#include "react/core/occupancy_grid.hpp"
#include "react/core/robot_state.hpp"
#include "react/core/scan.hpp"
#include "react/core/time.hpp"
#include "react/core/trajectory.hpp"

// How `react_inspect echo` prints one sample: a human-readable line (to_text) or one JSON
// object (to_json). Pure functions of the sample.
//
// JSON fields are named as in the domain types (react/core), in their order (ordered_json: the
// robot id and sequence number come first, where a reader looks); vectors become [x, y]. Fields
// that can be large are summarised, under their own name, by an object with their "size":
//   Formation::reference_path   {"size", "first", "last", "length"}
//   Formation::seed_paths       {"size", "waypoints"}  (waypoints per path, all equal)
//   PlannedTrajectory::pieces   {"size", "durations", "total_duration"}, plus "end_time",
//                               "start_position" and "end_position" beside it
//   LaserScan::ranges           {"size", "returns", "min", "max"} (over finite ranges;
//                               +inf is no return; min/max are null without returns)
//   OccupancyGrid::cells        {"size", "free", "occupied", "unknown", "intermediate"}
// AgentStatus::mode is its name ("following"); "fault_names" lists the bits of "faults".
// Stamps stay integer nanoseconds in JSON; text shows them as seconds.
namespace react::inspect {

nlohmann::ordered_json to_json(const Formation& formation);
nlohmann::ordered_json to_json(const PlannedTrajectory& trajectory);
nlohmann::ordered_json to_json(const RobotState& state);
nlohmann::ordered_json to_json(const LaserScan& scan);
nlohmann::ordered_json to_json(const TrackedObstacles& obstacles);
nlohmann::ordered_json to_json(const OccupancyGrid& map);
nlohmann::ordered_json to_json(const AgentStatus& status);

std::string to_text(const Formation& formation);
std::string to_text(const PlannedTrajectory& trajectory);
std::string to_text(const RobotState& state);
std::string to_text(const LaserScan& scan);
std::string to_text(const TrackedObstacles& obstacles);
std::string to_text(const OccupancyGrid& map);
std::string to_text(const AgentStatus& status);

// `j` on one line. Invalid UTF-8 (an agent's free-text detail) is replaced rather than thrown
// about: one bad byte must not end an echo session.
std::string dump_line(const nlohmann::ordered_json& j);

// A stamp as seconds with all nine digits of nanoseconds, e.g. "-1.000000005".
std::string format_stamp(TimeNs stamp);

// The names of the AgentFault bits set in `faults` ("drive", "heartbeat_lost", ...); bits
// without a name appear as hexadecimal numbers.
std::vector<std::string> fault_names(std::uint32_t faults);

}  // namespace react::inspect
