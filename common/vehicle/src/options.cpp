#include "react/vehicle/options.hpp"

#include <cmath>
#include <numbers>

#include "errors.hpp"

namespace react::vehicle {

double VehicleOptions::max_curvature() const { return std::tan(max_steering_angle) / wheelbase; }

react::Result<bool> validate(const VehicleOptions& options) {
  using detail::invalid;
  const auto positive = [](double x) { return std::isfinite(x) && x > 0.0; };
  const auto non_negative = [](double x) { return std::isfinite(x) && x >= 0.0; };
  if (!positive(options.length)) {
    return invalid("VehicleOptions.length", "must be finite and > 0", options.length);
  }
  if (!positive(options.width)) {
    return invalid("VehicleOptions.width", "must be finite and > 0", options.width);
  }
  if (!positive(options.wheelbase) || options.wheelbase > options.length) {
    return invalid("VehicleOptions.wheelbase", "must be finite, > 0 and <= length",
                   options.wheelbase);
  }
  if (!non_negative(options.rear_overhang) ||
      options.rear_overhang > options.length - options.wheelbase) {
    return invalid("VehicleOptions.rear_overhang", "must be in [0, length - wheelbase]",
                   options.rear_overhang);
  }
  if (!positive(options.max_speed)) {
    return invalid("VehicleOptions.max_speed", "must be finite and > 0", options.max_speed);
  }
  if (!positive(options.max_acceleration)) {
    return invalid("VehicleOptions.max_acceleration", "must be finite and > 0",
                   options.max_acceleration);
  }
  if (!positive(options.max_steering_angle) ||
      options.max_steering_angle >= std::numbers::pi / 2.0) {
    return invalid("VehicleOptions.max_steering_angle", "must be in (0, pi/2)",
                   options.max_steering_angle);
  }
  if (!positive(options.max_steering_rate)) {
    return invalid("VehicleOptions.max_steering_rate", "must be finite and > 0",
                   options.max_steering_rate);
  }
  if (!non_negative(options.speed_time_constant)) {
    return invalid("VehicleOptions.speed_time_constant", "must be finite and >= 0",
                   options.speed_time_constant);
  }
  if (!non_negative(options.steering_time_constant)) {
    return invalid("VehicleOptions.steering_time_constant", "must be finite and >= 0",
                   options.steering_time_constant);
  }
  return true;
}

}  // namespace react::vehicle
