#pragma once

#include "react/config/vehicle.hpp"
#include "react/vehicle/options.hpp"

// From the loaded vehicle.yaml to the vehicle library's options (the vehicle library does not
// read configuration, so this is where the two meet, like planner_options.hpp).
namespace react::config {

// Dimensions, wheelbase, limits and actuator lags; rear_overhang (not in vehicle.yaml) keeps
// VehicleOptions' default. The config is already validated.
vehicle::VehicleOptions vehicle_options(const VehicleConfig& vehicle);

}  // namespace react::config
