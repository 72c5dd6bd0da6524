#pragma once

#include <filesystem>
#include <string>
#include <string_view>

// The vehicle model shared by planner, controller and simulator: body, kinematic bicycle
// (wheelbase) and actuator limits (config/vehicle.yaml; reference in docs/configuration.md).
// Every key is optional; the defaults are the paper's robots.
namespace react::config {

// Body box (vehicle.yaml dimensions).
struct VehicleDimensions {
  double length = 0.22;  // length [m], > 0; default 0.22
  double width = 0.19;   // width [m], > 0; default 0.19
  double height = 0.13;  // height [m], > 0; default 0.13

  bool operator==(const VehicleDimensions&) const = default;
};

// Limits of the motion (vehicle.yaml limits).
struct VehicleLimits {
  double max_speed = 1.0;           // max_speed v_max [m/s], > 0; default 1.0
  double max_acceleration = 2.0;    // max_acceleration a_max [m/s^2], > 0; default 2.0
  double max_steering_angle = 0.5;  // max_steering_angle delta_max [rad], in (0, pi/2);
                                    //   default 0.5
  double max_steering_rate = 3.0;   // max_steering_rate [rad/s], > 0; default 3.0

  bool operator==(const VehicleLimits&) const = default;
};

// First-order lag of the actuators (vehicle.yaml actuators); 0 means no lag.
struct ActuatorLag {
  double speed_time_constant = 0.1;      // speed_time_constant [s], >= 0; default 0.1
  double steering_time_constant = 0.05;  // steering_time_constant [s], >= 0; default 0.05

  bool operator==(const ActuatorLag&) const = default;
};

// config/vehicle.yaml.
struct VehicleConfig {
  std::string source;            // file it was loaded from (for messages); not a key
  VehicleDimensions dimensions;  // dimensions: optional
  double wheelbase = 0.15;       // wheelbase L [m], > 0 and <= dimensions.length; default 0.15
  VehicleLimits limits;          // limits: optional
  ActuatorLag actuators;         // actuators: optional

  // kappa_max = tan(delta_max) / L [1/m] (paper Sec. IV-C).
  double max_curvature() const;

  // Compares every field, `source` included.
  bool operator==(const VehicleConfig&) const = default;
};

// Reads and validates a vehicle file. Throws ConfigError.
VehicleConfig load_vehicle(const std::filesystem::path& file);
// The same from text; `source_name` names it in errors. Throws ConfigError.
VehicleConfig parse_vehicle(std::string_view yaml, std::string_view source_name);

}  // namespace react::config
