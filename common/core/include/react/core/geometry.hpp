#pragma once

#include <Eigen/Core>

namespace react {

// A planar pose: position and heading (counter-clockwise from the x axis) [m, rad].
struct Pose2 {
  Eigen::Vector2d position = Eigen::Vector2d::Zero();
  double heading = 0.0;

  bool operator==(const Pose2&) const = default;
};

}  // namespace react
