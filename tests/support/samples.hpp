#pragma once

#include <cstdint>

#include "react/core/agent_status.hpp"
#include "react/core/formation.hpp"
#include "react/core/obstacles.hpp"
#include "react/core/occupancy_grid.hpp"
#include "react/core/robot_state.hpp"
#include "react/core/scan.hpp"
#include "react/core/trajectory.hpp"

// Valid samples of every message, each a deterministic function of its arguments, so that two
// processes can agree on what was sent without sending it twice.
namespace react::test {

Formation make_formation(std::uint32_t id);
PlannedTrajectory make_trajectory(RobotId robot, std::uint64_t seq);
RobotState make_robot_state(RobotId robot, std::uint64_t seq);
LaserScan make_scan(RobotId robot, std::uint64_t seq);
TrackedObstacles make_obstacles(std::uint64_t seq);
OccupancyGrid make_map(TimeNs stamp);
// A 2048 x 2048 map: the largest the IDL bound allows (4 MiB of cells).
OccupancyGrid make_large_map();
AgentStatus make_agent_status(RobotId robot, std::uint64_t seq);

}  // namespace react::test
