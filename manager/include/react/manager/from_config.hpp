#pragma once

#include <Eigen/Core>
#include <vector>

#include "react/core/ids.hpp"
#include "react/manager/formation_manager.hpp"

namespace react::config {
struct ScenarioConfig;
struct BoxObstacle;
}  // namespace react::config

// The manager's inputs from a scenario file (the only part of react_manager_core that knows
// react_config; the header only forward-declares it).
namespace react::manager {

struct ManagerSetup {
  ManagerOptions options;
  std::vector<Eigen::Vector2d> route;  // scenario route.waypoints
  double speed = 0.0;                  // scenario route.speed
  std::vector<RobotId> robots;         // scenario robots, in file order
};

// formation.* spacing, margin and initial_columns into `base`; static circles as discs, boxes
// as rows of discs (append_box_discs). Dynamic obstacles are not copied: the manager
// sees them as tracked obstacles.
// A box as the discs circumscribing the pieces of a grid it splits into, each no larger than
// kMaxBoxPiece or the box's short side (larger where that would take more than kMaxBoxDiscs): they
// cover it and stick out at most 0.31 of that beyond its faces (3 cm for 0.1 m pieces). One disc
// round a long wall would block the whole width, and one per short side of a thick block narrowed a
// 0.9 m passage between two such blocks to under one column (formation_manager_test BoxesAsDiscs).
inline constexpr double kMaxBoxPiece = 0.1;     // [m]
inline constexpr double kMaxBoxDiscs = 2000.0;  // per box: beyond, pieces grow
void append_box_discs(const config::BoxObstacle& box, std::vector<DiscObstacle>& discs);

ManagerSetup setup_from_scenario(const config::ScenarioConfig& scenario,
                                 const ManagerOptions& base = {});

}  // namespace react::manager
