#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "react/core/ids.hpp"
#include "react/core/time.hpp"

namespace react {

// The desired position of one robot as an offset in the formation frame (x forward along the
// reference path, y left).
struct FormationSlot {
  RobotId robot_id = 0;
  Eigen::Vector2d offset = Eigen::Vector2d::Zero();

  bool operator==(const FormationSlot&) const = default;
};

// A TCF-R2T grid path in world coordinates, one waypoint per seed step (paper Sec. III).
struct SeedPath {
  RobotId robot_id = 0;
  std::vector<Eigen::Vector2d> waypoints;

  bool operator==(const SeedPath&) const = default;
};

// The formation the manager publishes on react/formation: geometry, assignment (slots),
// reference motion of the virtual centre and the seed paths of the transition.
struct Formation {
  static constexpr std::size_t kMaxReferencePoints = 4096;
  static constexpr std::size_t kMaxSeedWaypoints = 1024;

  std::uint32_t id = 0;  // strictly increasing
  TimeNs stamp = 0;
  int columns = 0;
  std::vector<FormationSlot> slots;

  // The virtual centre moves along `reference_path` (world frame) at `reference_speed`; at
  // `reference_time` it is at arc length `reference_arc_length`.
  std::vector<Eigen::Vector2d> reference_path;
  double reference_speed = 0.0;
  TimeNs reference_time = 0;
  double reference_arc_length = 0.0;

  // All seed paths have the same length; waypoint k is at stamp + k * seed_step [s].
  double seed_step = 0.0;
  std::vector<SeedPath> seed_paths;

  bool operator==(const Formation&) const = default;
};

}  // namespace react
