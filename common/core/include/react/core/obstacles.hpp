#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "react/core/time.hpp"

namespace react {

// A tracked obstacle; predicted with constant velocity (paper Sec. IV-C, P_obs).
struct TrackedObstacle {
  std::uint32_t id = 0;
  Eigen::Vector2d position = Eigen::Vector2d::Zero();  // at the array's stamp
  Eigen::Vector2d velocity = Eigen::Vector2d::Zero();
  double radius = 0.0;

  bool operator==(const TrackedObstacle&) const = default;
};

// All tracked obstacles at one instant (topic react/obstacles).
struct TrackedObstacles {
  static constexpr std::size_t kMaxObstacles = 256;

  std::uint64_t seq = 0;
  TimeNs stamp = 0;
  std::vector<TrackedObstacle> obstacles;

  bool operator==(const TrackedObstacles&) const = default;
};

}  // namespace react
