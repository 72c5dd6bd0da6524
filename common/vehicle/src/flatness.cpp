#include "react/vehicle/flatness.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "errors.hpp"

namespace react::vehicle {
namespace {

double cross(const Eigen::Vector2d& u, const Eigen::Vector2d& w) {
  return u.x() * w.y() - u.y() * w.x();
}

// p''' of the piece that holds absolute time t (PlannedTrajectory exposes p, p' and p'' only).
// Same piece location as PlannedTrajectory's: the local time is clamped into the last piece.
Eigen::Vector2d jerk_at(const PlannedTrajectory& trajectory, TimeNs t) {
  if (t < trajectory.start_time || t > trajectory.end_time()) return Eigen::Vector2d::Zero();
  double local = to_seconds(t - trajectory.start_time);
  std::size_t index = 0;
  const std::size_t last = trajectory.pieces.size() - 1;
  while (index < last && local >= trajectory.pieces[index].duration) {
    local -= trajectory.pieces[index].duration;
    ++index;
  }
  local = std::min(local, trajectory.pieces[index].duration);
  const auto& c = trajectory.pieces[index].coefficients;
  // d^3/dt^3 of sum_k c_k t^k = 6 c3 + 24 c4 t + 60 c5 t^2.
  return 6.0 * c.col(3) + 24.0 * local * c.col(4) + 60.0 * local * local * c.col(5);
}

}  // namespace

react::Result<FlatState> flat_state(const FlatOutputs& outputs, double fallback_heading,
                                    const FlatnessOptions& options) {
  if (!std::isfinite(options.wheelbase) || options.wheelbase <= 0.0) {
    return detail::invalid("FlatnessOptions.wheelbase", "must be finite and > 0",
                           options.wheelbase);
  }
  if (!std::isfinite(options.min_speed) || options.min_speed <= 0.0) {
    return detail::invalid("FlatnessOptions.min_speed", "must be finite and > 0",
                           options.min_speed);
  }
  if (std::isnan(options.max_curvature) || options.max_curvature <= 0.0) {
    return detail::invalid("FlatnessOptions.max_curvature", "must be > 0 (infinity: no limit)",
                           options.max_curvature);
  }
  if (!outputs.position.allFinite() || !outputs.velocity.allFinite() ||
      !outputs.acceleration.allFinite() || !outputs.jerk.allFinite()) {
    return react::Error{"vehicle: flat_state: the flat outputs must be finite"};
  }
  const Eigen::Vector2d& v = outputs.velocity;
  const Eigen::Vector2d& a = outputs.acceleration;
  const double L = options.wheelbase;

  FlatState state;
  state.position = outputs.position;
  state.speed = v.norm();
  if (state.speed < options.min_speed) {
    if (!std::isfinite(fallback_heading)) {
      return detail::invalid("flat_state: fallback_heading", "must be finite below min_speed",
                             fallback_heading);
    }
    state.heading = std::remainder(fallback_heading, 2.0 * std::numbers::pi);
    state.acceleration = a.x() * std::cos(state.heading) + a.y() * std::sin(state.heading);
    state.heading_defined = false;
    return state;
  }
  const double s = state.speed;
  const double s2 = s * s;
  const double s3 = s2 * s;
  const double v_cross_a = cross(v, a);
  const double v_dot_a = v.dot(a);
  state.heading = std::atan2(v.y(), v.x());
  if (options.allow_reverse) {
    if (!std::isfinite(fallback_heading)) {
      return detail::invalid("flat_state: fallback_heading", "must be finite with allow_reverse",
                             fallback_heading);
    }
    // Backwards when p' points more than 90 degrees away from the caller's heading.
    state.reverse = std::cos(state.heading - fallback_heading) < 0.0;
  }
  // sign = -1 reversing (flatness.hpp, "Reversing"): speed, a_t and the steering curvature
  // change sign, the yaw rate does not.
  const double sign = state.reverse ? -1.0 : 1.0;
  if (state.reverse) {
    state.heading = std::remainder(state.heading + std::numbers::pi, 2.0 * std::numbers::pi);
    state.speed = -s;
  }
  state.acceleration = sign * v_dot_a / s;
  state.curvature = sign * v_cross_a / s3;
  state.yaw_rate = v_cross_a / s2;
  state.curvature_rate =
      sign * (cross(v, outputs.jerk) / s3 - 3.0 * v_cross_a * v_dot_a / (s3 * s2));
  // Finite inputs with s >= min_speed > 0 give finite outputs unless they overflow (checked
  // before the clamp, which would hide an overflowed rate).
  if (!std::isfinite(state.speed) || !std::isfinite(state.acceleration) ||
      !std::isfinite(state.curvature) || !std::isfinite(state.curvature_rate) ||
      !std::isfinite(state.yaw_rate)) {
    return react::Error{"vehicle: flat_state: the flat state overflows"};
  }
  if (std::abs(state.curvature) > options.max_curvature) {
    // Beyond what the vehicle can steer (flatness.hpp, "Curvature limit"): the limit, held.
    state.curvature = std::copysign(options.max_curvature, state.curvature);
    state.yaw_rate = state.curvature * state.speed;
    state.curvature_rate = 0.0;
    state.curvature_limited = true;
  }
  const double kl = state.curvature * L;
  state.steering = std::atan(kl);
  state.steering_rate = L * state.curvature_rate / (1.0 + kl * kl);
  if (!std::isfinite(state.steering_rate)) {
    return react::Error{"vehicle: flat_state: the flat state overflows"};
  }
  return state;
}

react::Result<FlatOutputs> flat_outputs_at(const PlannedTrajectory& trajectory, TimeNs t) {
  if (trajectory.pieces.empty()) {
    return react::Error{"vehicle: flat_outputs_at: the trajectory has no pieces"};
  }
  FlatOutputs outputs;
  outputs.position = trajectory.position_at(t);
  outputs.velocity = trajectory.velocity_at(t);
  outputs.acceleration = trajectory.acceleration_at(t);
  outputs.jerk = jerk_at(trajectory, t);
  if (!outputs.position.allFinite() || !outputs.velocity.allFinite() ||
      !outputs.acceleration.allFinite() || !outputs.jerk.allFinite()) {
    return react::Error{"vehicle: flat_outputs_at: the trajectory is not finite at t = " +
                        std::to_string(t) + " ns"};
  }
  return outputs;
}

}  // namespace react::vehicle
