#include "react/config/vehicle.hpp"

#include <cmath>
#include <numbers>

#include "reader.hpp"

namespace react::config {
namespace {

using detail::MapReader;

// 0 < delta_max < pi/2, named as such (the bound's digits would say less).
std::optional<std::string> check_steering_angle(double angle) {
  if (angle > 0.0 && angle < std::numbers::pi / 2.0) {
    return std::nullopt;
  }
  return "must be in (0, pi/2), got " + detail::format_number(angle);
}

VehicleConfig read_vehicle(const detail::Document& document) {
  VehicleConfig vehicle;
  vehicle.source = document.source.name;
  MapReader root = detail::root_map(document);
  const auto positive = detail::greater_than(0.0);
  const auto non_negative = detail::at_least(0.0);

  MapReader dimensions = root.optional_map("dimensions");
  dimensions.optional("length", vehicle.dimensions.length, positive);
  dimensions.optional("width", vehicle.dimensions.width, positive);
  dimensions.optional("height", vehicle.dimensions.height, positive);
  dimensions.finish();

  root.optional("wheelbase", vehicle.wheelbase, positive);
  if (vehicle.wheelbase > vehicle.dimensions.length) {
    root.fail_at("wheelbase", "must be <= dimensions.length (" +
                                  detail::format_number(vehicle.dimensions.length) + "), got " +
                                  detail::format_number(vehicle.wheelbase));
  }

  MapReader limits = root.optional_map("limits");
  limits.optional("max_speed", vehicle.limits.max_speed, positive);
  limits.optional("max_acceleration", vehicle.limits.max_acceleration, positive);
  limits.optional("max_steering_angle", vehicle.limits.max_steering_angle, check_steering_angle);
  limits.optional("max_steering_rate", vehicle.limits.max_steering_rate, positive);
  limits.finish();

  MapReader actuators = root.optional_map("actuators");
  actuators.optional("speed_time_constant", vehicle.actuators.speed_time_constant, non_negative);
  actuators.optional("steering_time_constant", vehicle.actuators.steering_time_constant,
                     non_negative);
  actuators.finish();

  root.finish();
  return vehicle;
}

}  // namespace

double VehicleConfig::max_curvature() const {
  return std::tan(limits.max_steering_angle) / wheelbase;
}

VehicleConfig load_vehicle(const std::filesystem::path& file) {
  return read_vehicle(detail::read_document(file));
}

VehicleConfig parse_vehicle(std::string_view yaml, std::string_view source_name) {
  return read_vehicle(detail::parse_document(yaml, source_name));
}

}  // namespace react::config
