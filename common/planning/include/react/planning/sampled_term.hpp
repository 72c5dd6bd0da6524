#pragma once

#include <Eigen/Core>

// The constraint and objective terms of JSTP that are sampled along the trajectory (paper
// Sec. IV-C, eq. equ-p-obs): P = sum_i T_i / K_i sum_{j=0}^{K_i} omega_j g(p(t_j), ...), with
// t_j = j T_i / K_i the time within piece i, tau_j = sum_{r<i} T_r + t_j the time since the
// trajectory's start (add the start time for a global timestamp), and trapezoidal weights
// omega = (1/2, 1, ..., 1, 1/2). A term supplies the pointwise penalty g and its partial
// derivatives; the sampler (jstp.hpp) applies the weights and the chain rule to c and T,
// including tau_j's dependence on every earlier duration.
namespace react::planning {

// The trajectory's state at one sample.
struct SampleState {
  Eigen::Vector2d p = Eigen::Vector2d::Zero();  // position
  Eigen::Vector2d v = Eigen::Vector2d::Zero();  // velocity
  Eigen::Vector2d a = Eigen::Vector2d::Zero();  // acceleration
  Eigen::Vector2d j = Eigen::Vector2d::Zero();  // jerk
  double tau = 0.0;                             // [s] since the trajectory's start (tau_j)
  int piece = 0;                                // i
  int index = 0;                                // j
};

// Partial derivatives of g with respect to the sample's state. Terms add to them.
struct SampleGradient {
  Eigen::Vector2d p = Eigen::Vector2d::Zero();
  Eigen::Vector2d v = Eigen::Vector2d::Zero();
  Eigen::Vector2d a = Eigen::Vector2d::Zero();
  Eigen::Vector2d j = Eigen::Vector2d::Zero();
  double tau = 0.0;  // through what the term queries at tau (others' trajectories, obstacles)

  void set_zero() { *this = SampleGradient{}; }
};

// One sampled term. evaluate() returns g at the sample (already weighted by the term's own
// weight lambda, not by the trapezoid) and adds dg/d(state) to `gradient`. Pure: no state
// changes between calls; preallocate whatever it needs in its constructor or set-up.
class SampledTerm {
 public:
  virtual ~SampledTerm() = default;
  virtual double evaluate(const SampleState& state, SampleGradient& gradient) const = 0;
};

}  // namespace react::planning
