#include "react/planning/jstp.hpp"

#include <ceres/ceres.h>

#include <cmath>

#include "react/trajectory/time_map.hpp"

namespace react::planning {
namespace {

using Basis = Eigen::Matrix<double, 6, 1>;

// beta(t) = [1, t, ..., t^5]^T and its first four derivatives (columns 0..4).
Eigen::Matrix<double, 6, 5> bases(double t) {
  const double t2 = t * t;
  const double t3 = t2 * t;
  const double t4 = t3 * t;
  const double t5 = t4 * t;
  Eigen::Matrix<double, 6, 5> b;
  b.col(0) << 1.0, t, t2, t3, t4, t5;
  b.col(1) << 0.0, 1.0, 2.0 * t, 3.0 * t2, 4.0 * t3, 5.0 * t4;
  b.col(2) << 0.0, 0.0, 2.0, 6.0 * t, 12.0 * t2, 20.0 * t3;
  b.col(3) << 0.0, 0.0, 0.0, 6.0, 24.0 * t, 60.0 * t2;
  b.col(4) << 0.0, 0.0, 0.0, 0.0, 24.0, 120.0 * t;
  return b;
}

// Ceres works on y = k x. L-BFGS is scale-invariant after its first iteration, but its first
// step is a unit step along -gradient: with the cubic penalties that lands where the cost is
// astronomically large, and the Wolfe search then settles for a step so small that the
// tolerances end the solve. k is chosen so that the first step moves x by `first_step`.
class CeresObjective final : public ceres::FirstOrderFunction {
 public:
  CeresObjective(const JstpObjective& objective, double scale)
      : objective_(objective), scale_(scale), x_(objective.num_parameters()) {}
  bool Evaluate(const double* y, double* cost, double* gradient) const override {
    ++evaluations_;
    for (int k = 0; k < x_.size(); ++k) x_(k) = y[k] / scale_;
    if (!objective_.evaluate(x_.data(), cost, gradient)) return false;
    if (gradient != nullptr) {
      for (int k = 0; k < x_.size(); ++k) gradient[k] /= scale_;
    }
    return true;
  }
  int NumParameters() const override { return objective_.num_parameters(); }
  int evaluations() const { return evaluations_; }

 private:
  const JstpObjective& objective_;
  double scale_;
  mutable Eigen::VectorXd x_;
  mutable int evaluations_ = 0;  // Ceres' summary does not count line-search evaluations
};

}  // namespace

JstpObjective::JstpObjective(const JstpProblem& problem, const JstpOptions& options)
    : problem_(problem),
      options_(options),
      pieces_(static_cast<int>(problem.initial_durations.size())) {
  (void)minco_.reset(problem.head, problem.tail, pieces_ > 0 ? pieces_ : 1);
  durations_ = problem.initial_durations;
  tau_.resize(pieces_);
  for (int i = 0; i < pieces_; ++i) {
    const Result<double> tau = trajectory::tau_from_duration(durations_(i));
    tau_(i) = tau.ok() ? tau.value() : 0.0;
  }
}

int JstpObjective::num_parameters() const {
  return 2 * (pieces_ - 1) + (options_.optimize_durations ? pieces_ : 0);
}

Eigen::VectorXd JstpObjective::initial_parameters() const {
  Eigen::VectorXd x(num_parameters());
  for (int k = 0; k < pieces_ - 1; ++k) x.segment<2>(2 * k) = problem_.initial_points.col(k);
  if (options_.optimize_durations) x.tail(pieces_) = tau_;
  return x;
}

void JstpObjective::unpack(const double* x, Eigen::Matrix2Xd& points,
                           Eigen::VectorXd& durations) const {
  points.resize(2, pieces_ - 1);
  for (int k = 0; k < pieces_ - 1; ++k) points.col(k) = Eigen::Vector2d(x[2 * k], x[2 * k + 1]);
  if (options_.optimize_durations) {
    const Eigen::Map<const Eigen::VectorXd> tau(x + 2 * (pieces_ - 1), pieces_);
    trajectory::durations_from_tau(tau, durations);
  } else {
    durations = problem_.initial_durations;
  }
}

// The sampled terms (paper eq. equ-p-obs): P = sum_i T_i / K sum_j omega_j g(t_j, tau_j) with
// t_j = j T_i / K and tau_j = sum_{r<i} T_r + t_j. Chain rule:
//   dP/dc_i += w beta^(n)(t_j) dg/dp^(n)                      (n = 0..3)
//   dP/dT_i += omega_j g / K + w (dg/dstate . d state/dt + dg/dtau) j / K
//   dP/dT_r += w dg/dtau   for every r < i                    (tau_j depends on earlier T)
double JstpObjective::sampled_cost(Eigen::MatrixX2d& grad_c, Eigen::VectorXd& grad_T) const {
  const int k_samples = options_.samples_per_piece;
  const Eigen::MatrixX2d& c = minco_.coefficients();
  double cost = 0.0;
  double start = 0.0;
  tau_suffix_.setZero(pieces_);
  for (int i = 0; i < pieces_; ++i) {
    const double duration = durations_(i);
    const auto ci = c.block<6, 2>(6 * i, 0);
    double piece_tau_gradient = 0.0;
    for (int j = 0; j <= k_samples; ++j) {
      const double omega = (j == 0 || j == k_samples) ? 0.5 : 1.0;
      const double s = static_cast<double>(j) / k_samples;
      const double t = s * duration;
      const Eigen::Matrix<double, 6, 5> b = bases(t);
      const Basis b0 = b.col(0);
      const Basis b1 = b.col(1);
      const Basis b2 = b.col(2);
      const Basis b3 = b.col(3);
      const Basis b4 = b.col(4);
      SampleState state;
      state.p = ci.transpose() * b0;
      state.v = ci.transpose() * b1;
      state.a = ci.transpose() * b2;
      state.j = ci.transpose() * b3;
      state.tau = start + t;
      state.piece = i;
      state.index = j;
      SampleGradient gradient;
      double g = 0.0;
      for (const SampledTerm* term : problem_.terms) g += term->evaluate(state, gradient);
      if (g == 0.0 && gradient.p.isZero() && gradient.v.isZero() && gradient.a.isZero() &&
          gradient.j.isZero() && gradient.tau == 0.0) {
        continue;
      }
      const double w = omega * duration / k_samples;
      cost += w * g;
      grad_c.block<6, 2>(6 * i, 0) +=
          w * (b0 * gradient.p.transpose() + b1 * gradient.v.transpose() +
               b2 * gradient.a.transpose() + b3 * gradient.j.transpose());
      const Eigen::Vector2d snap = ci.transpose() * b4;
      const double along = gradient.p.dot(state.v) + gradient.v.dot(state.a) +
                           gradient.a.dot(state.j) + gradient.j.dot(snap);
      grad_T(i) += omega * g / k_samples + w * (along + gradient.tau) * s;
      piece_tau_gradient += w * gradient.tau;
    }
    tau_suffix_(i) = piece_tau_gradient;
    start += duration;
  }
  // dP/dT_r += sum over later pieces i > r of their dg/dtau contributions.
  double later = 0.0;
  for (int r = pieces_ - 1; r >= 0; --r) {
    grad_T(r) += later;
    later += tau_suffix_(r);
  }
  return cost;
}

bool JstpObjective::evaluate(const double* x, double* cost, double* gradient) const {
  unpack(x, points_, durations_);
  if (!points_.allFinite() || !durations_.allFinite()) return false;
  if (!minco_.generate(points_, durations_).ok()) return false;

  grad_c_.setZero(6 * pieces_, 2);
  grad_T_.setZero(pieces_);
  double value = sampled_cost(grad_c_, grad_T_);

  // P_ctrl: the jerk energy; P_time: the total duration.
  value += options_.weight_ctrl * minco_.energy() + options_.weight_time * durations_.sum();
  if (!std::isfinite(value)) return false;
  *cost = value;
  if (gradient == nullptr) return true;

  minco_.energy_gradient_c(energy_grad_c_);
  minco_.energy_gradient_T(energy_grad_T_);
  grad_c_ += options_.weight_ctrl * energy_grad_c_;
  grad_T_ += options_.weight_ctrl * energy_grad_T_;
  grad_T_.array() += options_.weight_time;
  if (!minco_.propagate_gradient(grad_c_, grad_T_, grad_q_, total_grad_T_).ok()) return false;
  for (int k = 0; k < pieces_ - 1; ++k) {
    gradient[2 * k] = grad_q_(0, k);
    gradient[2 * k + 1] = grad_q_(1, k);
  }
  if (options_.optimize_durations) {
    const double* tau = x + 2 * (pieces_ - 1);
    for (int i = 0; i < pieces_; ++i) {
      gradient[2 * (pieces_ - 1) + i] = total_grad_T_(i) * trajectory::duration_derivative(tau[i]);
    }
  }
  return true;
}

JstpSolver::JstpSolver(JstpOptions options) : options_(options) {}
JstpSolver::~JstpSolver() = default;

Result<JstpResult> JstpSolver::solve(const JstpProblem& problem) {
  const int pieces = static_cast<int>(problem.initial_durations.size());
  if (pieces < 1) return Error{"JSTP needs at least one piece"};
  if (problem.initial_points.cols() != pieces - 1) {
    return Error{"JSTP: " + std::to_string(problem.initial_points.cols()) +
                 " intermediate points for " + std::to_string(pieces) + " pieces, need " +
                 std::to_string(pieces - 1)};
  }
  if (!problem.initial_points.allFinite() || !problem.head.allFinite() ||
      !problem.tail.allFinite()) {
    return Error{"JSTP: non-finite boundary state or intermediate point"};
  }
  for (int i = 0; i < pieces; ++i) {
    const double t = problem.initial_durations(i);
    if (!std::isfinite(t) || !(t > 0.0)) {
      return Error{"JSTP: duration " + std::to_string(i) + " must be finite and > 0"};
    }
  }
  if (options_.samples_per_piece < 1 || options_.max_iterations < 1 || options_.lbfgs_memory < 1 ||
      !(options_.time_cap_s > 0.0) || options_.weight_ctrl < 0.0 || options_.weight_time < 0.0) {
    return Error{"JSTP: invalid options"};
  }

  JstpObjective objective(problem, options_);
  Eigen::VectorXd x = objective.initial_parameters();
  JstpResult result;
  if (!objective.evaluate(x.data(), &result.initial_cost, nullptr)) {
    return Error{"JSTP: the initial guess gives no valid trajectory"};
  }
  Eigen::VectorXd initial_gradient(x.size());
  double unused = 0.0;
  (void)objective.evaluate(x.data(), &unused, initial_gradient.data());
  const double gradient_norm = initial_gradient.norm();
  const double scale = gradient_norm > options_.first_step && std::isfinite(gradient_norm)
                           ? std::sqrt(gradient_norm / options_.first_step)
                           : 1.0;
  Eigen::VectorXd y = scale * x;
  auto* function = new CeresObjective(objective, scale);  // owned by gradient_problem
  ceres::GradientProblem gradient_problem(function);
  ceres::GradientProblemSolver::Options solver_options;
  solver_options.line_search_direction_type = ceres::LBFGS;
  solver_options.line_search_type = ceres::WOLFE;  // the only one Ceres' L-BFGS accepts
  solver_options.use_approximate_eigenvalue_bfgs_scaling = true;
  solver_options.max_lbfgs_rank = options_.lbfgs_memory;
  solver_options.max_num_iterations = options_.max_iterations;
  solver_options.max_solver_time_in_seconds = options_.time_cap_s;
  solver_options.function_tolerance = options_.function_tolerance;
  solver_options.gradient_tolerance = options_.gradient_tolerance;
  // The first L-BFGS step (unit length along -gradient) can land where the cubic penalties
  // are astronomically large; the Wolfe search then takes a tiny step, which must not end the
  // solve through the parameter tolerance. The BFGS scaling fixes the step length afterwards.
  solver_options.parameter_tolerance = options_.parameter_tolerance;
  solver_options.logging_type = ceres::SILENT;
  ceres::GradientProblemSolver::Summary summary;
  ceres::Solve(solver_options, gradient_problem, y.data(), &summary);
  x = y / scale;

  objective.unpack(x.data(), result.points, result.durations);
  if (!objective.evaluate(x.data(), &result.cost, nullptr)) {
    return Error{"JSTP: the solver ended on an invalid trajectory"};
  }
  result.iterations = static_cast<int>(summary.iterations.size());
  result.evaluations = function->evaluations();
  result.time_capped = summary.termination_type == ceres::NO_CONVERGENCE &&
                       summary.message.find("time") != std::string::npos;
  result.termination = summary.message;
  return result;
}

}  // namespace react::planning
