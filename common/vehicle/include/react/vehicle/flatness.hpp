#pragma once

#include <Eigen/Core>
#include <limits>

#include "react/core/result.hpp"
#include "react/core/time.hpp"
#include "react/core/trajectory.hpp"

// Differential flatness of the kinematic bicycle (paper Sec. IV-B): with the rear-axle position
// p = (x, y) as flat output, every state and input follows from p and its derivatives:
//   speed         v      = |p'|
//   heading       theta  = atan2(p'_y, p'_x)
//   acceleration  a_t    = p' . p'' / |p'|             (longitudinal)
//   curvature     kappa  = p'' . M p' / |p'|^3 = (p' x p'') / |p'|^3   (paper Sec. IV-C, P_dyn)
//   yaw rate      omega  = kappa v = (p' x p'') / |p'|^2
//   steering      delta  = atan(kappa L)                               (paper Sec. IV-C, P_dyn)
//   its rates     kappa' = (p' x p''') / |p'|^3 - 3 (p' x p'')(p' . p'') / |p'|^5,
//                 delta' = L kappa' / (1 + (kappa L)^2)
// where u x w = u_x w_y - u_y w_x. The robot drives forwards (v >= 0, heading along p').
//
// Reversing (FlatnessOptions::allow_reverse). An Ackermann robot can back up: then its heading
// is opposite to p' and the same flat output gives
//   heading theta = atan2(p') + pi,  speed v = -|p'| (signed),  a_t = -p' . p'' / |p'|,
//   kappa = -(p' x p'') / |p'|^3 (the steering curvature tan(delta) / L = omega / v, with the
//   same yaw rate omega = (p' x p'') / |p'|^2), kappa' and delta' likewise negated.
// Which of the two the robot is doing is not in p: it is taken from continuity with the
// caller's heading (the `fallback_heading`, i.e. the robot's or the last reference heading):
// reversing when p' points more than 90 degrees away from it. A trajectory that slows to a stop
// and comes back along its path (a cusp, where p' flips) is then driven forwards up to the cusp
// and backwards after it, with the heading continuous.
//
// Near-zero speed. Below FlatnessOptions::min_speed the heading of p' is not defined (and kappa
// blows up as 1/|p'|^2 around a stop), so there: theta is the caller's fallback heading (the
// robot's current heading, or the last defined reference heading), kappa, omega, delta and their
// rates are 0 and a_t is p'' projected on that heading. The outputs are always finite.
//
// Curvature limit. Just above min_speed kappa can still be huge: a trajectory that starts from
// rest while already turning (lateral jerk) has kappa ~ omega / v, and the unclamped formulas
// give delta near pi/2 and a steering rate of tens of rad/s, which no Ackermann robot can follow.
// With FlatnessOptions::max_curvature (the vehicle's kappa_max = tan(delta_max) / L), a larger
// |kappa| is clamped to it before the atan: curvature, yaw rate and steering are those of the
// limit (sign kept), their rates 0 (the clamped value is constant there), and curvature_limited
// says so. The default (infinity) is the pure flatness map above.
namespace react::vehicle {

// The flat output and its first three derivatives at one instant.
struct FlatOutputs {
  Eigen::Vector2d position = Eigen::Vector2d::Zero();      // p [m]
  Eigen::Vector2d velocity = Eigen::Vector2d::Zero();      // p' [m/s]
  Eigen::Vector2d acceleration = Eigen::Vector2d::Zero();  // p'' [m/s^2]
  Eigen::Vector2d jerk = Eigen::Vector2d::Zero();          // p''' [m/s^3]
};

struct FlatnessOptions {
  double wheelbase = 0.15;  // L [m], > 0; default vehicle.yaml's
  double min_speed = 0.01;  // speed epsilon [m/s], > 0; below it see "Near-zero speed"
  // |kappa| limit [1/m], > 0 (infinity allowed); see "Curvature limit". Default infinity: none.
  double max_curvature = std::numeric_limits<double>::infinity();
  // Allow reversing (see "Reversing"): p' more than 90 degrees from fallback_heading is driven
  // backwards. Default false: always forwards, heading along p'.
  bool allow_reverse = false;
};

// States and inputs of the bicycle along the flat output.
struct FlatState {
  Eigen::Vector2d position = Eigen::Vector2d::Zero();  // rear-axle centre [m]
  double heading = 0.0;                                // theta [rad], in [-pi, pi]
  double speed = 0.0;                                  // v [m/s], < 0 only when reversing
  double acceleration = 0.0;                           // a_t [m/s^2]
  double curvature = 0.0;                              // kappa [1/m], positive left
  double curvature_rate = 0.0;                         // kappa' [1/(m s)]
  double yaw_rate = 0.0;                               // omega [rad/s]
  double steering = 0.0;                               // delta [rad], in (-pi/2, pi/2)
  double steering_rate = 0.0;                          // delta' [rad/s]
  bool heading_defined = true;                         // false below min_speed (heading = fallback)
  bool curvature_limited = false;                      // kappa clamped to max_curvature
  bool reverse = false;  // driven backwards (allow_reverse only; see "Reversing")
};

// The flat state of `outputs`. An error if an input or option is not finite (max_curvature may
// be +infinity), or wheelbase, min_speed or max_curvature is not > 0; `fallback_heading` is only
// read below min_speed and, with allow_reverse, to choose the direction (then it must be finite).
react::Result<FlatState> flat_state(const FlatOutputs& outputs, double fallback_heading,
                                    const FlatnessOptions& options = {});

// p, p', p'' and p''' of a planned trajectory at absolute time t, with PlannedTrajectory's
// conventions: before the start and after the end the end point is held and the derivatives
// are zero. An error if it has no pieces or the result is not finite.
react::Result<FlatOutputs> flat_outputs_at(const PlannedTrajectory& trajectory, TimeNs t);

}  // namespace react::vehicle
