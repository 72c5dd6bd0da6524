#pragma once

#include <algorithm>
#include <cmath>

// The exact response of one actuator to a constant command: x' = clamp((u - x) / tau, +-r), a
// first-order lag with time constant tau >= 0 whose rate is limited to r > 0. While
// |u - x| > r tau the rate limit binds and x ramps at r; then x approaches u exponentially with
// tau (or, for tau = 0, sits on u). Both phases have a closed form, so x(s) is exact for any s.
namespace react::vehicle::detail {

class LagResponse {
 public:
  LagResponse(double x0, double target, double tau, double rate)
      : x0_(x0), target_(target), tau_(tau), rate_(rate) {
    const double error = target - x0;
    sign_ = error > 0.0 ? 1.0 : (error < 0.0 ? -1.0 : 0.0);
    ramp_end_ = std::max(0.0, (std::abs(error) - rate * tau) / rate);
  }

  // Time at which the ramp ends (0 if there is none).
  double ramp_end() const { return ramp_end_; }

  double value(double s) const {
    if (s <= ramp_end_) return x0_ + sign_ * rate_ * s;
    if (tau_ <= 0.0) return target_;
    return target_ - remaining_error() * std::exp(-(s - ramp_end_) / tau_);
  }

  double rate(double s) const {
    if (s < ramp_end_) return sign_ * rate_;
    if (tau_ <= 0.0) return 0.0;
    return remaining_error() * std::exp(-(s - ramp_end_) / tau_) / tau_;
  }

 private:
  // u - x when the exponential phase starts.
  double remaining_error() const { return ramp_end_ > 0.0 ? sign_ * rate_ * tau_ : target_ - x0_; }

  double x0_;
  double target_;
  double tau_;
  double rate_;
  double sign_ = 0.0;
  double ramp_end_ = 0.0;
};

}  // namespace react::vehicle::detail
