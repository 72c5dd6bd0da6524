#pragma once

#include <cstdint>

#include "react/core/geometry.hpp"
#include "react/core/ids.hpp"
#include "react/core/time.hpp"

namespace react {

// The measured state of one robot: enough to give MINCO its initial (p, v, a) through the
// bicycle model's flatness (paper Sec. IV-B). Topic react/robot_state.
struct RobotState {
  RobotId robot_id = 0;
  std::uint64_t seq = 0;
  TimeNs stamp = 0;
  Pose2 pose;                 // rear-axle centre, world frame
  double speed = 0.0;         // signed longitudinal speed [m/s]
  double acceleration = 0.0;  // longitudinal [m/s^2]
  double steering = 0.0;      // front-wheel steering angle delta [rad], positive left

  bool operator==(const RobotState&) const = default;
};

}  // namespace react
