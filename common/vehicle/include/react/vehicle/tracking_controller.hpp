#pragma once

#include <optional>

#include "react/core/result.hpp"
#include "react/core/time.hpp"
#include "react/core/trajectory.hpp"
#include "react/vehicle/bicycle_model.hpp"
#include "react/vehicle/flatness.hpp"
#include "react/vehicle/options.hpp"

// Trajectory tracking: the 50 Hz controller between the planner's trajectory and the drives.
//
// Law: Kanayama's tracking law (Kanayama et al., ICRA 1990) with the angular rate written as a
// curvature for the bicycle. With the errors of the reference (p_r, theta_r) in the robot frame,
//   e_x = cos(theta) dx + sin(theta) dy,  e_y = -sin(theta) dx + cos(theta) dy,
//   e_theta = wrap(theta_r - theta),      (dx, dy) = p_r - p,
// it commands
//   v_cmd     = v_r cos(e_theta) + k_x e_x                              [+ tau_v a_r]
//   kappa_cmd = kappa_r + k_y e_y + k_theta sin(e_theta)
//   delta_cmd = atan(kappa_cmd L)                                       [+ tau_delta delta_r']
// with v_r, a_r, kappa_r, delta_r' from differential flatness (flatness.hpp, paper Sec. IV-B).
//
// Why this law. The reference is a time-parameterised trajectory, and the formation needs the
// robot at p_r(t) at time t (paper Sec. IV-C evaluates every trajectory at global time tau), so
// the along-track error matters as much as the lateral one: Kanayama's law feeds back both, and
// it is globally stable for the unicycle for positive gains with a Lyapunov proof. Path-only
// laws (pure pursuit, Stanley, rear-wheel feedback) drop the timing. Kanayama writes
// omega = omega_r + v_r (k_y e_y + k_theta sin e_theta); divided by v_r it is kappa_cmd above
// (the same law while the robot runs at v_r), so the steering gains act per metre travelled and the
// (linearised) lateral error obeys e_y'' + k_theta e_y' + k_y e_y = 0 in arc length whatever the
// speed (critically damped for k_theta = 2 sqrt(k_y)). The bracketed terms invert the actuators'
// first-order lag, x_cmd = x + tau x', exactly while no limit binds: without them the steering
// would trail the curvature by tau_delta and the robot would cut every bend.
//
// Limits. The command is clamped to [0, v_max] and [-delta_max, delta_max]; acceleration and
// steering-rate limits are the drives' (the model's). The controller never reverses: a robot ahead
// of its reference stops and lets it catch up. Heading errors beyond 90 degrees make v_r cos
// e_theta negative and tend to stop the robot too; recovering from them is the planner's job, which
// replans from the robot's state.
//
// Near-zero reference speed (stops, starts): flatness gives no heading there; the controller holds
// the last defined reference heading (initially the robot's), with zero feedforward curvature.
//
// Bad input never produces a NaN command: a non-finite robot state gives an emergency stop with
// the steering command at zero; a missing or non-finite reference a stop (speed 0, normal lag) with
// the steering held where it is. The status says which.
//
// Pure and deterministic; the only state is the held heading. No allocation.
namespace react::vehicle {

struct TrackingOptions {
  double k_longitudinal = 2.0;  // k_x [1/s], >= 0; default 2 (well inside 1 / tau_v = 10)
  double k_lateral = 25.0;      // k_y [1/m^2], >= 0; default 25: errors decay as exp(-5 s/m)
  double k_heading = 10.0;      // k_theta [1/m], >= 0; default 10 = 2 sqrt(k_y), critical
  bool compensate_lag = true;   // add tau_v a_r and tau_delta delta_r' (see above); default on
  double min_speed = 0.01;      // flatness speed epsilon [m/s], > 0; default 0.01
};

enum class TrackingStatus {
  kTracking,          // a command from the law above
  kInvalidState,      // the robot state was not finite: emergency stop
  kInvalidReference,  // no pieces or a non-finite reference: stop
};

struct TrackingOutput {
  VehicleCommand command;
  TrackingStatus status = TrackingStatus::kTracking;
  FlatState reference;              // the reference state used (kTracking only)
  double longitudinal_error = 0.0;  // e_x [m], positive: the reference is ahead
  double lateral_error = 0.0;       // e_y [m], positive: the reference is to the left
  double heading_error = 0.0;       // e_theta [rad]
};

class TrackingController {
 public:
  // An error if `vehicle` does not validate or a gain is negative or not finite or min_speed is
  // not > 0.
  static react::Result<TrackingController> create(const VehicleOptions& vehicle,
                                                  const TrackingOptions& options = {});

  // The command that tracks the reference whose flat outputs at this instant are `reference`.
  TrackingOutput update(const VehicleState& state, const FlatOutputs& reference);
  // The same with the reference read from `trajectory` at absolute time `now`.
  TrackingOutput update(const VehicleState& state, const PlannedTrajectory& trajectory, TimeNs now);

  // Forgets the held reference heading (a new trajectory that starts at rest).
  void reset() { held_heading_.reset(); }

  const VehicleOptions& vehicle() const { return vehicle_; }
  const TrackingOptions& options() const { return options_; }

 private:
  TrackingController(const VehicleOptions& vehicle, const TrackingOptions& options)
      : vehicle_(vehicle), options_(options) {}

  VehicleOptions vehicle_;
  TrackingOptions options_;
  std::optional<double> held_heading_;
};

}  // namespace react::vehicle
