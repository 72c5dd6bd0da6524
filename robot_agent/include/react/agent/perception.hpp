#pragma once

#include <Eigen/Core>
#include <span>
#include <vector>

#include "react/core/ids.hpp"
#include "react/core/robot_state.hpp"
#include "react/core/time.hpp"
#include "react/core/trajectory.hpp"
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

// The others' plans as the planner and its safety check use them. A robot whose latest plan is
// older than stale_after_s, or that has none, while its state is known (its agent gone, cut
// off or not yet up: the robot stops on its own, the drives' heartbeat) is planned round where
// its state says it is: braking from its measured position and velocity at the state's stamp
// to rest at `deceleration` [m/s^2], then standing until hold_s after `now` (DESIGN: "treat
// stale ones as obstacles"). A plan kept past its agent would have the others plan round where
// the robot would have driven, not where it stands.
struct StandInOptions {
  double stale_after_s = 0.5;  // [s], > 0; default 0.5: over 3 x the plans' 0.15 s max interval
  double deceleration = 2.0;   // [m/s^2], > 0; default 2.0 (the drives' profile deceleration)
  double hold_s = 1.5;         // [s], >= 0; default 1.5 (the safety check's horizon)
};
void stand_in_for_stale_plans(std::vector<PlannedTrajectory>& others,
                              std::span<const RobotState> states, RobotId self, TimeNs now,
                              const StandInOptions& options = {});

}  // namespace react::agent
