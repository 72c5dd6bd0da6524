#pragma once

#include <Eigen/Core>

#include "react/core/result.hpp"

// The smooth positive time parameterisation T = f(tau) that turns the constrained piece
// durations T_i > 0 into unconstrained optimisation variables tau_i (paper Sec. IV, JSTP
// optimises over (q, T)). The map is the rational one common in the MINCO literature:
//
//   f(tau) = tau^2 / 2 + tau + 1          for tau > 0
//   f(tau) = 1 / (tau^2 / 2 - tau + 1)    for tau <= 0
//
// Properties: f(tau) > 0 for every real tau, f' > 0 (strictly increasing), f(0) = 1,
// f'(0) = 1, f''(0) = 1 from both sides, so f is C^2 (the third derivative jumps at 0; C^2 is
// what a quasi-Newton line search needs). It grows only quadratically for tau -> +inf (no
// overflow, unlike exp) and decays like 2 / tau^2 for tau -> -inf, so it never reaches 0.
// The inverse is closed form: tau = sqrt(2T - 1) - 1 for T >= 1, 1 - sqrt(2/T - 1) for T < 1.
// All functions are pure; a non-finite tau yields a non-finite result.
namespace react::trajectory {

// T = f(tau).
double duration_from_tau(double tau);
// df/dtau at tau (> 0 for every finite tau).
double duration_derivative(double tau);
// tau = f^{-1}(T); an error if T is not finite or not positive.
react::Result<double> tau_from_duration(double duration);

// Element-wise T = f(tau); `durations` is resized to tau's size (no allocation if it already
// has it).
void durations_from_tau(const Eigen::Ref<const Eigen::VectorXd>& tau, Eigen::VectorXd& durations);
// Chain rule: grad_tau_i = grad_T_i * f'(tau_i). An error if grad_T.size() != tau.size();
// `grad_tau` is resized to it. grad_tau may be the same vector as grad_T.
react::Result<bool> tau_gradient(const Eigen::Ref<const Eigen::VectorXd>& tau,
                                 const Eigen::Ref<const Eigen::VectorXd>& grad_T,
                                 Eigen::VectorXd& grad_tau);

}  // namespace react::trajectory
