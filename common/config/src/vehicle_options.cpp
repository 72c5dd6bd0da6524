#include "react/config/vehicle_options.hpp"

namespace react::config {

vehicle::VehicleOptions vehicle_options(const VehicleConfig& c) {
  vehicle::VehicleOptions o;
  o.wheelbase = c.wheelbase;
  o.length = c.dimensions.length;
  o.width = c.dimensions.width;
  o.max_speed = c.limits.max_speed;
  o.max_acceleration = c.limits.max_acceleration;
  o.max_steering_angle = c.limits.max_steering_angle;
  o.max_steering_rate = c.limits.max_steering_rate;
  o.speed_time_constant = c.actuators.speed_time_constant;
  o.steering_time_constant = c.actuators.steering_time_constant;
  return o;
}

}  // namespace react::config
