#include "react/trajectory/time_map.hpp"

#include <cmath>
#include <string>

namespace react::trajectory {

double duration_from_tau(double tau) {
  if (tau > 0.0) return (0.5 * tau + 1.0) * tau + 1.0;
  const double denominator = (0.5 * tau - 1.0) * tau + 1.0;
  return 1.0 / denominator;
}

double duration_derivative(double tau) {
  if (tau > 0.0) return tau + 1.0;
  // f = 1/g, g = tau^2/2 - tau + 1, f' = -g'/g^2 = (1 - tau)/g^2.
  const double g = (0.5 * tau - 1.0) * tau + 1.0;
  return (1.0 - tau) / (g * g);
}

react::Result<double> tau_from_duration(double duration) {
  if (!std::isfinite(duration) || !(duration > 0.0)) {
    return react::Error{"tau_from_duration: duration must be finite and positive, got " +
                        std::to_string(duration)};
  }
  if (duration >= 1.0) return std::sqrt(2.0 * duration - 1.0) - 1.0;
  return 1.0 - std::sqrt(2.0 / duration - 1.0);
}

void durations_from_tau(const Eigen::Ref<const Eigen::VectorXd>& tau, Eigen::VectorXd& durations) {
  durations.resize(tau.size());
  for (Eigen::Index i = 0; i < tau.size(); ++i) durations(i) = duration_from_tau(tau(i));
}

react::Result<bool> tau_gradient(const Eigen::Ref<const Eigen::VectorXd>& tau,
                                 const Eigen::Ref<const Eigen::VectorXd>& grad_T,
                                 Eigen::VectorXd& grad_tau) {
  if (grad_T.size() != tau.size()) {
    return react::Error{"tau_gradient: grad_T has " + std::to_string(grad_T.size()) +
                        " entries, tau has " + std::to_string(tau.size())};
  }
  grad_tau.resize(tau.size());
  for (Eigen::Index i = 0; i < tau.size(); ++i) {
    grad_tau(i) = grad_T(i) * duration_derivative(tau(i));
  }
  return true;
}

}  // namespace react::trajectory
