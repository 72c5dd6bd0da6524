#pragma once

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "react/core/result.hpp"
#include "react/planning/sampled_term.hpp"
#include "react/trajectory/minco.hpp"

// Joint spatio-temporal trajectory planning (JSTP, paper Sec. IV, eq. equ-optimization):
//   min_{q, T}  lambda^T [P_inter, P_obs, P_dyn, P_form, P_ctrl, P_time]
// over a MINCO trajectory c = M(q, T) (paper Sec. IV-A). The sampled terms (inter-robot,
// obstacles, dynamics, formation) are SampledTerms; P_ctrl is MINCO's jerk energy and P_time
// the total duration. The durations are optimised through the positive map T = f(tau), so the
// problem stays unconstrained; JSTP-Spatial keeps T fixed. Solved with Ceres' line-search
// L-BFGS (Wolfe line search). Ceres headers stay in src/.
namespace react::planning {

struct JstpOptions {
  int samples_per_piece = 16;         // K_i, >= 1
  double weight_ctrl = 1.0;           // lambda_ctrl on the jerk energy, >= 0
  double weight_time = 10.0;          // lambda_time on sum T, >= 0
  bool optimize_durations = true;     // false: JSTP-Spatial (T fixed, only q optimised)
  int max_iterations = 20;            // L-BFGS iterations, >= 1
  double time_cap_s = 0.02;           // solver time cap [s]; the 20 Hz loop must never overrun
  double function_tolerance = 1e-10;  // |delta cost| / cost; Wolfe steps that fail early end
                                      //   a solve at 1e-6 far from the optimum
  double gradient_tolerance = 1e-6;
  double parameter_tolerance = 1e-14;  // relative step size that ends the solve
  // Length of L-BFGS's first step in x = [q, tau] (Ceres starts with a unit step along the
  // gradient; the parameters are scaled so that it has this length), > 0.
  double first_step = 0.05;
  int lbfgs_memory = 8;  // L-BFGS history (Ceres max_lbfgs_rank), >= 1
};

// One planning problem: boundary states, the initial guess and the sampled terms.
struct JstpProblem {
  trajectory::BoundaryState head;         // p, v, a at the start
  trajectory::BoundaryState tail;         // p, v, a at the end (the robot's slot at the horizon)
  Eigen::Matrix2Xd initial_points;        // q, 2 x (M - 1)
  Eigen::VectorXd initial_durations;      // T, M, all > 0
  std::vector<const SampledTerm*> terms;  // not owned; may be empty
};

struct JstpResult {
  Eigen::Matrix2Xd points;    // optimal q
  Eigen::VectorXd durations;  // optimal T
  double initial_cost = 0.0;
  double cost = 0.0;
  int iterations = 0;
  int evaluations = 0;
  bool time_capped = false;  // stopped by time_cap_s
  std::string termination;   // Ceres' message
};

// The objective alone: value and gradient with respect to x = [q (column-major), tau], or
// [q] for JSTP-Spatial. Used by the solver and by tests (finite differences).
class JstpObjective {
 public:
  JstpObjective(const JstpProblem& problem, const JstpOptions& options);

  int num_parameters() const;
  // x from the problem's initial guess.
  Eigen::VectorXd initial_parameters() const;
  // Cost at x; fills `gradient` (same size as x) when not null. False if x gives no valid
  // trajectory (non-finite values).
  bool evaluate(const double* x, double* cost, double* gradient) const;
  // (q, T) from x.
  void unpack(const double* x, Eigen::Matrix2Xd& points, Eigen::VectorXd& durations) const;

 private:
  double sampled_cost(Eigen::MatrixX2d& grad_c, Eigen::VectorXd& grad_T) const;

  const JstpProblem& problem_;
  JstpOptions options_;
  int pieces_;
  // Work buffers of evaluate(); mutable because Ceres calls a const Evaluate.
  mutable trajectory::MincoS3 minco_;
  mutable Eigen::Matrix2Xd points_;
  mutable Eigen::VectorXd durations_;
  mutable Eigen::VectorXd tau_;
  mutable Eigen::MatrixX2d grad_c_;
  mutable Eigen::VectorXd grad_T_;
  mutable Eigen::VectorXd energy_grad_T_;
  mutable Eigen::MatrixX2d energy_grad_c_;
  mutable Eigen::Matrix2Xd grad_q_;
  mutable Eigen::VectorXd total_grad_T_;
  mutable Eigen::VectorXd tau_suffix_;
};

// Solves JSTP problems. Errors: bad options, inconsistent sizes, non-positive durations.
class JstpSolver {
 public:
  explicit JstpSolver(JstpOptions options = {});
  ~JstpSolver();

  Result<JstpResult> solve(const JstpProblem& problem);

 private:
  JstpOptions options_;
};

}  // namespace react::planning
