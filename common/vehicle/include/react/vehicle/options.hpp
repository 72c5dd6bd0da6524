#pragma once

#include "react/core/result.hpp"

// The vehicle as the model, the controller and the AEB see it: an Ackermann robot as a kinematic
// bicycle (paper Sec. IV-B) whose reference point is the rear-axle centre, with its body box and
// actuator limits. The defaults are config/vehicle.yaml's (the paper's robots); react_vehicle does
// not depend on react_config, so the agent copies the loaded VehicleConfig into this struct.
namespace react::vehicle {

struct VehicleOptions {
  double wheelbase = 0.15;  // L [m], > 0 and <= length; default 0.15 (wheelbase)
  double length = 0.22;     // body length [m], > 0; default 0.22 (dimensions.length)
  double width = 0.19;      // body width [m], > 0; default 0.19 (dimensions.width)
  // Body behind the rear axle [m], in [0, length - wheelbase]; default 0.035: the axles centred
  // in the body. Not in vehicle.yaml (the paper gives only the box); it places the footprint.
  double rear_overhang = 0.035;
  double max_speed = 1.0;           // v_max [m/s], > 0, both directions; default 1.0
  double max_acceleration = 2.0;    // a_max [m/s^2], > 0, also the braking limit; default 2.0
  double max_steering_angle = 0.5;  // delta_max [rad], in (0, pi/2); default 0.5
  double max_steering_rate = 3.0;   // [rad/s], > 0; default 3.0
  // First-order lag of the drives, x' = (x_cmd - x) / tau, tau >= 0 [s], 0 = none.
  double speed_time_constant = 0.1;      // tau_v; default 0.1
  double steering_time_constant = 0.05;  // tau_delta; default 0.05

  // kappa_max = tan(delta_max) / L [1/m] (paper Sec. IV-C, P_dyn).
  double max_curvature() const;
};

// An error naming the first field that breaks its rule (and its value), else true.
react::Result<bool> validate(const VehicleOptions& options);

}  // namespace react::vehicle
