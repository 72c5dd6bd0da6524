#include "react/canopen/motor_model.hpp"

#include <algorithm>
#include <cmath>

namespace react::canopen {
namespace {

// Moves `value` toward `goal` by at most `step` (>= 0).
double approach(double value, double goal, double step) {
  if (value < goal) return std::min(goal, value + step);
  return std::max(goal, value - step);
}

// The ramp rate for changing velocity from `from` to `to`: acceleration when speeding up in the
// same direction, deceleration otherwise (slowing down, or through zero).
double ramp_rate(double from, double to, const MotorRamps& ramps) {
  const bool speeding_up = (from >= 0.0 && to > from) || (from <= 0.0 && to < from);
  return speeding_up ? ramps.acceleration : ramps.deceleration;
}

}  // namespace

MotorModel::MotorModel(Loop loop, double time_constant, double position)
    : loop_(loop),
      tau_(std::max(0.0, time_constant)),
      position_(position),
      demand_position_(position) {}

void MotorModel::track(double target, const MotorRamps& ramps, double dt) {
  if (dt <= 0.0) return;
  if (loop_ == Loop::kVelocity) {
    const double goal = std::clamp(target, -ramps.max_velocity, ramps.max_velocity);
    // With a change of sign the ramp first decelerates to zero, then accelerates.
    const double rate = ramp_rate(demand_velocity_, goal, ramps);
    demand_velocity_ = approach(demand_velocity_, goal, rate * dt);
    demand_position_ += demand_velocity_ * dt;
  } else {
    // Trapezoidal profile: the fastest velocity from which the deceleration still stops at the
    // target, capped at the profile velocity.
    const double error = target - demand_position_;
    const double reachable = std::sqrt(2.0 * ramps.deceleration * std::abs(error));
    const double wanted = std::copysign(std::min(ramps.max_velocity, reachable), error);
    const double rate = ramp_rate(demand_velocity_, wanted, ramps);
    demand_velocity_ = approach(demand_velocity_, wanted, rate * dt);
    const double next = demand_position_ + demand_velocity_ * dt;
    // Arrive exactly instead of oscillating around the target in discrete steps.
    if ((target - next) * error <= 0.0 ||
        (std::abs(error) <= std::abs(demand_velocity_) * dt &&
         std::abs(demand_velocity_) <= ramps.deceleration * dt * 2.0)) {
      demand_position_ = target;
      demand_velocity_ = 0.0;
    } else {
      demand_position_ = next;
    }
  }
  follow(dt);
}

void MotorModel::ramp_to_stop(double deceleration, double dt) {
  if (dt <= 0.0) return;
  demand_velocity_ = approach(demand_velocity_, 0.0, deceleration * dt);
  demand_position_ += demand_velocity_ * dt;
  follow(dt);
}

void MotorModel::coast(double dt) {
  if (dt <= 0.0) return;
  demand_velocity_ = 0.0;
  if (loop_ == Loop::kVelocity) {
    demand_position_ = position_;
    follow(dt);
  } else {
    demand_position_ = position_;
    velocity_ = 0.0;
  }
}

void MotorModel::follow(double dt) {
  // Exact discretisation of the first-order lag over dt, with the demand held.
  const double alpha = tau_ > 0.0 ? 1.0 - std::exp(-dt / tau_) : 1.0;
  if (loop_ == Loop::kVelocity) {
    const double previous = velocity_;
    velocity_ += alpha * (demand_velocity_ - velocity_);
    position_ += 0.5 * (previous + velocity_) * dt;
  } else {
    const double previous = position_;
    position_ += alpha * (demand_position_ - position_);
    velocity_ = (position_ - previous) / dt;
  }
}

bool MotorModel::at_rest(double threshold) const {
  return demand_velocity_ == 0.0 && std::abs(velocity_) <= threshold;
}

}  // namespace react::canopen
