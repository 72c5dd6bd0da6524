#pragma once

#include <Eigen/Core>
#include <span>
#include <vector>

#include "react/core/ids.hpp"
#include "react/core/robot_state.hpp"
#include "react/core/time.hpp"
#include "react/vehicle/options.hpp"

// What the planner takes from the robot's LiDAR. Returns from other robots' bodies are theirs:
// P_inter and the safety check handle the robots through their broadcast plans, so as static
// points they would count twice and deadlock robots beside each other (every candidate "too
// close to an obstacle"). The AEB masks them the same way (vehicle/aeb.hpp mask_margin).
namespace react::agent {

inline constexpr double kRobotReturnMargin = 0.05;  // [m] default of mask_robot_returns

// Removes from `points` every point within `margin` of the body of a robot in `robots` other
// than `self`, each body at its state's pose moved along its heading at its speed from the
// state's stamp to `at` (the scan's stamp; at most kMaskPredictionLimit either way), so that
// states older than the scan (another robot's arrive at a few Hz) still cover the body.
inline constexpr double kMaskPredictionLimit = 0.25;  // [s]
void mask_robot_returns(std::vector<Eigen::Vector2d>& points, std::span<const RobotState> robots,
                        RobotId self, const vehicle::VehicleOptions& vehicle, TimeNs at,
                        double margin = kRobotReturnMargin);

}  // namespace react::agent
