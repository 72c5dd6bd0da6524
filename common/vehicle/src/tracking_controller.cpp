#include "react/vehicle/tracking_controller.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "errors.hpp"

namespace react::vehicle {

// cos(90 - 20 degrees): the band round 90 degrees within which the direction is kept.
constexpr double kDirectionBand = 0.3420201433256687;
namespace {

bool finite(const VehicleState& state) {
  return state.pose.position.allFinite() && std::isfinite(state.pose.heading) &&
         std::isfinite(state.speed) && std::isfinite(state.steering);
}

// The commands for bad input (tracking_controller.hpp): an emergency stop with the steering at
// zero without a usable state, a stop with the steering held without a usable reference.
TrackingOutput invalid_state() {
  TrackingOutput out;
  out.status = TrackingStatus::kInvalidState;
  out.command.emergency_stop = true;
  return out;
}

TrackingOutput invalid_reference(const VehicleState& state, double max_steering_angle) {
  TrackingOutput out;
  out.status = TrackingStatus::kInvalidReference;
  out.command.steering = std::clamp(state.steering, -max_steering_angle, max_steering_angle);
  return out;
}

}  // namespace

double feedforward_fade(double reference_speed, double blend_speed) {
  if (!(blend_speed > 0.0)) return 1.0;
  const double x = reference_speed / blend_speed;
  return -std::expm1(-x * x);  // 1 - exp(-x^2), accurate for small x
}

react::Result<TrackingController> TrackingController::create(const VehicleOptions& vehicle,
                                                             const TrackingOptions& options) {
  if (auto valid = validate(vehicle); !valid) return valid.error();
  const auto gain = [](double k) { return std::isfinite(k) && k >= 0.0; };
  if (!gain(options.k_longitudinal)) {
    return detail::invalid("TrackingOptions.k_longitudinal", "must be finite and >= 0",
                           options.k_longitudinal);
  }
  if (!gain(options.k_lateral)) {
    return detail::invalid("TrackingOptions.k_lateral", "must be finite and >= 0",
                           options.k_lateral);
  }
  if (!gain(options.k_heading)) {
    return detail::invalid("TrackingOptions.k_heading", "must be finite and >= 0",
                           options.k_heading);
  }
  if (!std::isfinite(options.min_speed) || options.min_speed <= 0.0) {
    return detail::invalid("TrackingOptions.min_speed", "must be finite and > 0",
                           options.min_speed);
  }
  if (!gain(options.max_reverse_speed)) {
    return detail::invalid("TrackingOptions.max_reverse_speed", "must be finite and >= 0",
                           options.max_reverse_speed);
  }
  if (!gain(options.feedforward_blend_speed)) {
    return detail::invalid("TrackingOptions.feedforward_blend_speed", "must be finite and >= 0",
                           options.feedforward_blend_speed);
  }
  return TrackingController(vehicle, options);
}

TrackingOutput TrackingController::update(const VehicleState& state, const FlatOutputs& reference) {
  if (!finite(state)) return invalid_state();
  const double max_delta = vehicle_.max_steering_angle;

  FlatnessOptions flatness;
  flatness.wheelbase = vehicle_.wheelbase;
  flatness.min_speed = options_.min_speed;
  flatness.max_curvature = vehicle_.max_curvature();
  flatness.allow_reverse = options_.max_reverse_speed > 0.0;
  // Forwards or backwards: as the robot faces, not as the held reference heading (which a
  // reference turning at a crawl rotates round while the robot stands; tracking_controller.hpp,
  // "Reversing"), switching only beyond 90 +- 20 degrees from the robot's heading
  // (kDirectionBand), so that a reference near 90 degrees off does not flip it every period. The
  // fallback heading handed to flat_state makes it take that direction; at rest the held
  // heading stands in for the undefined one.
  double fallback = held_heading_.value_or(state.pose.heading);
  if (reference.velocity.norm() >= options_.min_speed && flatness.allow_reverse) {
    const double along = std::atan2(reference.velocity.y(), reference.velocity.x());
    const double c = std::cos(along - state.pose.heading);
    const bool reverse = c < -kDirectionBand || (c <= kDirectionBand && held_reverse_);
    fallback = reverse ? along + std::numbers::pi : along;
  }
  const react::Result<FlatState> flat = flat_state(reference, fallback, flatness);
  if (!flat) return invalid_reference(state, max_delta);
  const FlatState& r = *flat;
  if (r.heading_defined) {
    held_heading_ = r.heading;
    held_reverse_ = r.reverse;
  }
  const bool reverse = held_reverse_;  // this reference's direction, or the last moving one's

  // Errors of the reference in the robot frame (Kanayama's e_x, e_y, e_theta).
  const double c = std::cos(state.pose.heading);
  const double s = std::sin(state.pose.heading);
  const Eigen::Vector2d d = r.position - state.pose.position;
  const double e_x = c * d.x() + s * d.y();
  const double e_y = -s * d.x() + c * d.y();
  const double e_theta = std::remainder(r.heading - state.pose.heading, 2.0 * std::numbers::pi);

  // The steering feedforward, faded in from rest (tracking_controller.hpp, "Starting from rest").
  const double fade = feedforward_fade(std::abs(r.speed), options_.feedforward_blend_speed);
  double speed = r.speed * std::cos(e_theta) + options_.k_longitudinal * e_x;
  // Reversing flips the heading gain (tracking_controller.hpp, "Reversing").
  const double heading_gain = reverse ? -options_.k_heading : options_.k_heading;
  const double curvature =
      fade * r.curvature + options_.k_lateral * e_y + heading_gain * std::sin(e_theta);
  double steering = std::atan(curvature * vehicle_.wheelbase);
  if (options_.compensate_lag) {
    speed += vehicle_.speed_time_constant * r.acceleration;
    steering += fade * vehicle_.steering_time_constant * r.steering_rate;
  }

  // Finite but absurd inputs (positions near the double range) can still overflow to NaN here.
  if (std::isnan(speed) || std::isnan(steering)) return invalid_reference(state, max_delta);
  TrackingOutput out;
  out.command.speed = reverse ? std::clamp(speed, -options_.max_reverse_speed, 0.0)
                              : std::clamp(speed, 0.0, vehicle_.max_speed);
  out.command.steering = std::clamp(steering, -max_delta, max_delta);
  out.reference = r;
  out.longitudinal_error = e_x;
  out.lateral_error = e_y;
  out.heading_error = e_theta;
  return out;
}

TrackingOutput TrackingController::update(const VehicleState& state,
                                          const PlannedTrajectory& trajectory, TimeNs now) {
  if (!finite(state)) return invalid_state();
  const react::Result<FlatOutputs> reference = flat_outputs_at(trajectory, now);
  if (!reference) return invalid_reference(state, vehicle_.max_steering_angle);
  return update(state, *reference);
}

}  // namespace react::vehicle
