#include "react/canopen/fleet_options.hpp"

namespace react::canopen {

Cia402DriverOptions driver_options(const config::RobotConfig& robot) {
  constexpr TimeNs kNsPerMs = 1'000'000;
  const config::DriveConfig& d = robot.drives;
  Cia402DriverOptions o;
  o.traction_node = robot.can.traction_node;
  o.steering_node = robot.can.steering_node;
  o.master_node = d.master_node;
  o.traction.wheel_radius = d.wheel_radius;
  o.traction.gear_ratio = d.gear_ratio;
  o.traction.counts_per_radian = d.traction_counts_per_radian;
  o.steering.counts_per_radian = d.steering_counts_per_radian;
  o.max_speed = d.max_speed;
  o.max_acceleration = d.max_acceleration;
  o.quick_stop_deceleration = d.quick_stop_deceleration;
  o.max_steering_angle = d.max_steering_angle;
  o.max_steering_rate = d.max_steering_rate;
  o.max_steering_acceleration = d.max_steering_acceleration;
  o.heartbeat_period = d.heartbeat_period_ms * kNsPerMs;
  o.heartbeat_timeout = d.heartbeat_timeout_ms * kNsPerMs;
  o.pdo_period = d.pdo_period_ms * kNsPerMs;
  o.sdo_timeout = d.sdo_timeout_ms * kNsPerMs;
  o.command_timeout = d.command_timeout_ms * kNsPerMs;
  return o;
}

}  // namespace react::canopen
