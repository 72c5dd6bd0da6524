#include "react/agent/perception.hpp"

#include <algorithm>
#include <cmath>

#include "react/planning/safety.hpp"
#include "react/vehicle/footprint.hpp"

namespace react::agent {

void mask_robot_returns(std::vector<Eigen::Vector2d>& points, std::span<const RobotState> robots,
                        RobotId self, const vehicle::VehicleOptions& vehicle, TimeNs at,
                        double margin) {
  for (const RobotState& robot : robots) {
    if (robot.robot_id == self) continue;
    const double dt =
        std::clamp(to_seconds(at - robot.stamp), -kMaskPredictionLimit, kMaskPredictionLimit);
    const Eigen::Vector2d heading(std::cos(robot.pose.heading), std::sin(robot.pose.heading));
    const Pose2 pose{robot.pose.position + robot.speed * dt * heading, robot.pose.heading};
    const vehicle::OrientedBox body = vehicle::footprint_at(pose, vehicle);
    std::erase_if(points, [&](const Eigen::Vector2d& q) {
      return vehicle::signed_distance(body, q) < margin;
    });
  }
}

void stand_in_for_stale_plans(std::vector<PlannedTrajectory>& others,
                              std::span<const RobotState> states, RobotId self, TimeNs now,
                              const StandInOptions& options) {
  const TimeNs stale_after = from_seconds(options.stale_after_s);
  for (const RobotState& state : states) {
    if (state.robot_id == self || !state.pose.position.allFinite()) continue;
    const auto plan = std::find_if(others.begin(), others.end(), [&](const PlannedTrajectory& t) {
      return t.robot_id == state.robot_id;
    });
    if (plan != others.end() && now - plan->stamp <= stale_after) continue;
    const Eigen::Vector2d velocity =
        state.speed * Eigen::Vector2d(std::cos(state.pose.heading), std::sin(state.pose.heading));
    const TimeNs from = std::min(state.stamp, now);
    PlannedTrajectory stand = planning::braking_trajectory(
        state.pose.position, velocity.allFinite() ? velocity : Eigen::Vector2d::Zero(),
        Eigen::Vector2d::Zero(), from, options.deceleration,
        options.hold_s + to_seconds(now - from));
    stand.robot_id = state.robot_id;
    stand.stamp = now;
    if (plan != others.end()) {
      *plan = std::move(stand);
    } else {
      others.push_back(std::move(stand));
    }
  }
}

}  // namespace react::agent
