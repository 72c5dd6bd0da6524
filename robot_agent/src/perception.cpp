#include "react/agent/perception.hpp"

#include <algorithm>
#include <cmath>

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

}  // namespace react::agent
