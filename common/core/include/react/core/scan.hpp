#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "react/core/geometry.hpp"
#include "react/core/ids.hpp"
#include "react/core/time.hpp"

namespace react {

// A 2-D laser scan (topic react/scan). A range of +infinity means no return (REP 117).
struct LaserScan {
  static constexpr std::size_t kMaxRays = 4096;

  RobotId robot_id = 0;
  std::uint64_t seq = 0;
  TimeNs stamp = 0;
  Pose2 sensor_pose;  // world frame at `stamp`
  float angle_min = 0.0F;
  float angle_increment = 0.0F;
  float range_min = 0.0F;
  float range_max = 0.0F;
  std::vector<float> ranges;

  bool operator==(const LaserScan&) const = default;
};

// The world-frame points of a scan's returns (finite ranges in [range_min, range_max]), in ray
// order: the static obstacle points the planner and the AEB use. The second form reuses `out`.
std::vector<Eigen::Vector2d> scan_points(const LaserScan& scan);
void scan_points(const LaserScan& scan, std::vector<Eigen::Vector2d>& out);

}  // namespace react
