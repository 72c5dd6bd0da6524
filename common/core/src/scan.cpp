#include "react/core/scan.hpp"

#include <cmath>

namespace react {

void scan_points(const LaserScan& scan, std::vector<Eigen::Vector2d>& out) {
  out.clear();
  for (std::size_t i = 0; i < scan.ranges.size(); ++i) {
    const float range = scan.ranges[i];
    if (!std::isfinite(range) || range < scan.range_min || range > scan.range_max) continue;
    const double angle = scan.sensor_pose.heading + static_cast<double>(scan.angle_min) +
                         static_cast<double>(i) * static_cast<double>(scan.angle_increment);
    out.push_back(scan.sensor_pose.position +
                  static_cast<double>(range) * Eigen::Vector2d(std::cos(angle), std::sin(angle)));
  }
}

std::vector<Eigen::Vector2d> scan_points(const LaserScan& scan) {
  std::vector<Eigen::Vector2d> points;
  points.reserve(scan.ranges.size());
  scan_points(scan, points);
  return points;
}

}  // namespace react
