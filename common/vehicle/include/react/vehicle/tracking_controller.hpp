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
//   kappa_cmd = w kappa_r + k_y e_y + k_theta sin(e_theta)
//   delta_cmd = atan(kappa_cmd L)                                     [+ w tau_delta delta_r']
// with v_r, a_r, kappa_r, delta_r' from differential flatness (flatness.hpp, paper Sec. IV-B),
// kappa_r clamped to kappa_max, and w the fade of "Starting from rest" (1 once under way).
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
// steering-rate limits are the drives' (the model's). Along a forward reference the controller
// does not reverse: a robot ahead of its reference stops and lets it catch up. Heading errors
// beyond 90 degrees make v_r cos e_theta negative and tend to stop the robot too; recovering from
// them is the planner's job, which replans from the robot's state.
//
// Reversing (max_reverse_speed > 0). When the reference's velocity points more than 90 degrees
// away from where the robot faces (flatness.hpp, "Reversing": e.g. the planner's trajectory
// stops and backs up to a slot behind the robot) the reference is driven backwards: v_r < 0 and
// theta_r = the heading of -p', the same law with the command clamped to [-max_reverse_speed, 0],
// and the heading gain's sign flipped, kappa_cmd = w kappa_r + k_y e_y - k_theta sin(e_theta):
// linearised, e_y'' + sgn(v) k_theta |v| e_y' + k_y v^2 e_y = 0, so with the forward sign the
// lateral error would grow when v < 0 (the lateral gain keeps its sign). While the reference
// stands still the direction of its last moving instant is kept, and within 20 degrees of 90
// the direction does not change (no flipping every period). The robot's heading decides,
// not the held reference heading: a reference that creeps just above min_speed while its
// velocity turns round (a replanned start from rest) would rotate the held heading by half a
// turn while the robot stands, and a reference then driving off ahead of the robot would be
// taken for one backing up behind it (TrackingController.AReferenceTurningAtACrawl...).
//
// Near-zero reference speed (stops, starts): flatness gives no heading there; the controller holds
// the last defined reference heading (initially the robot's), with zero feedforward curvature.
//
// Starting from rest. A trajectory that leaves rest while turning (lateral jerk) has
// kappa_r ~ omega_r / v_r: 0 below min_speed, then 20 1/m and a steering rate of -15 rad/s just
// above it, so the command would jump from straight to full lock in one period. Two measures:
//  - the reference curvature is clamped to kappa_max before the atan (flatness.hpp, "Curvature
//    limit"), so delta_r and delta_r' are those of a steerable reference;
//  - both steering feedforward terms, kappa_r and tau_delta delta_r', are faded in with the
//    reference speed, w = 1 - exp(-(v_r / v_blend)^2) (feedforward_fade below), so the feedforward
//    grows from 0 as the reference leaves rest and the command changes by less than the drive's
//    rate limit per period (measured 0.045 rad per 20 ms against 0.06 allowed, for a start at
//    0.5 m/s^2 with 0.2 m/s^3 of lateral jerk). The feedback terms are not faded.
// Why this shape, not v_r / (v_r + v_blend): that fade's deficit v_blend / (v_r + v_blend) decays
// only as 1 / v_r and is paid by a lateral error of about deficit * kappa_r / k_y everywhere.
// Smoothing the start needs v_blend ~ 0.1 m/s, i.e. 17 % of the curvature at 0.5 m/s (4.9 mm
// lateral RMS on the sine test instead of 0.4 mm). The Gaussian fade starts as (v_r / v_blend)^2,
// smoother still, and is 1 to 1e-4 from 3 v_blend on: the tracking above 0.3 m/s is unchanged.
//
// Bad input never produces a NaN command: a non-finite robot state gives an emergency stop with
// the steering command at zero; a missing or non-finite reference a stop (speed 0, normal lag) with
// the steering held where it is. The status says which.
//
// Pure and deterministic; the only state is the held heading and direction. No allocation.
namespace react::vehicle {

struct TrackingOptions {
  double k_longitudinal = 2.0;  // k_x [1/s], >= 0; default 2 (well inside 1 / tau_v = 10)
  double k_lateral = 25.0;      // k_y [1/m^2], >= 0; default 25: errors decay as exp(-5 s/m)
  double k_heading = 10.0;      // k_theta [1/m], >= 0; default 10 = 2 sqrt(k_y), critical
  bool compensate_lag = true;   // add tau_v a_r and tau_delta delta_r' (see above); default on
  double min_speed = 0.01;      // flatness speed epsilon [m/s], > 0; default 0.01
  // v_blend [m/s], >= 0, 0: no fade. The steering feedforward is faded in with the reference
  // speed (see "Starting from rest"). Default 0.1: a start at 0.5 m/s^2 passes v_blend in 0.2 s,
  // longer than the drive needs to steer to full lock (0.17 s at 3 rad/s).
  double feedforward_blend_speed = 0.1;
  // Fastest reverse command [m/s], finite, >= 0; 0: never reverse. Default 0.3: slowly (the
  // AEB predicts the motion with the signed speed, so it covers reversing too).
  double max_reverse_speed = 0.3;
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

// The feedforward fade w = 1 - exp(-(v_r / v_blend)^2) in [0, 1] (see "Starting from rest");
// 1 for v_blend <= 0.
double feedforward_fade(double reference_speed, double blend_speed);

class TrackingController {
 public:
  // An error if `vehicle` does not validate, a gain or feedforward_blend_speed is negative or not
  // finite, or min_speed is not > 0.
  static react::Result<TrackingController> create(const VehicleOptions& vehicle,
                                                  const TrackingOptions& options = {});

  // The command that tracks the reference whose flat outputs at this instant are `reference`.
  TrackingOutput update(const VehicleState& state, const FlatOutputs& reference);
  // The same with the reference read from `trajectory` at absolute time `now`.
  TrackingOutput update(const VehicleState& state, const PlannedTrajectory& trajectory, TimeNs now);

  // Forgets the held reference heading and direction (a new trajectory that starts at rest).
  void reset() {
    held_heading_.reset();
    held_reverse_ = false;
  }

  const VehicleOptions& vehicle() const { return vehicle_; }
  const TrackingOptions& options() const { return options_; }

 private:
  TrackingController(const VehicleOptions& vehicle, const TrackingOptions& options)
      : vehicle_(vehicle), options_(options) {}

  VehicleOptions vehicle_;
  TrackingOptions options_;
  std::optional<double> held_heading_;
  bool held_reverse_ = false;  // the direction of the last moving reference
};

}  // namespace react::vehicle
