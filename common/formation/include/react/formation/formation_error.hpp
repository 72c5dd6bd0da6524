#pragma once

#include <Eigen/Core>

#include "react/formation/laplacian.hpp"

// The formation error of the formation-maintenance term P_form (paper Sec. IV-C,
// eq. equ.formation_function):
//
//   f_e(p_1, ..., p_N) = || L(p) - L* ||_F^2 = tr{ (L - L*)^T (L - L*) },
//
// with L the (plain or normalised) Laplacian of the current positions and L* that of the desired
// formation (Sec. II-A, laplacian.hpp). f_e is zero at the desired formation (and at every
// translate of it; with the normalised Laplacian also at every scaled copy), and depends on the
// relative positions only, so its gradient sums to zero over the robots.
//
// Gradient (derived by hand; checked against central differences in the tests). With E = L - L*
// (symmetric) and one weight w_uv per unordered pair {u, v},
//
//   d f_e / d p_u = sum_{v != u} G_uv * 2 W^2 (p_u - p_v),      (d w_uv / d p_u = 2 W^2 (p_u -
//   p_v))
//
// where G_uv = d f_e / d w_uv is
//
//   plain:       G_uv = 2 (E_uu + E_vv - 2 E_uv),
//                since L_uv = -w_uv and L_uu = d_u = sum_v w_uv;
//   normalised:  G_uv = 2 M_uv r_u r_v - c_u - c_v,   with r_u = d_u^{-1/2},
//                S_uv = w_uv r_u r_v (so L_sym,uv = -S_uv), M_uv = d f_e / d S_uv = -2 E_uv
//                and c_u = r_u^2 sum_v M_uv S_uv, which collects d r_u / d d_u = -r_u^3 / 2
//                through d_u = sum_v w_uv. The diagonal of L_sym is constantly 1 and adds nothing.
//
// Evaluation is O(N^2), allocation-free after construction: the workspace is owned by the object
// and sized once. Consequently one FormationError must not be evaluated from two threads at the
// same time (copies are independent).
namespace react::formation {

// planner.yaml formation.
struct FormationErrorOptions {
  LaplacianKind kind = LaplacianKind::kNormalized;  // laplacian: default normalized (Sec. V-B)
  double a = 1.0;  // a of W = diag(a, 1) in w_uv, finite and > 0; default 1.0
};

class FormationError {
 public:
  // L* from the desired positions (e.g. the formation's slot offsets, one column per robot in
  // the order that the evaluated positions will use). Throws std::invalid_argument if there are
  // no robots, a position is not finite, or options.a is not finite and > 0.
  explicit FormationError(const PositionsRef& desired_positions,
                          const FormationErrorOptions& options = {});

  // L* given directly (of the kind options.kind says). Throws std::invalid_argument unless it is
  // square, non-empty, finite and symmetric, or if options.a is not finite and > 0.
  static FormationError from_laplacian(const Eigen::MatrixXd& desired_laplacian,
                                       const FormationErrorOptions& options = {});

  int num_robots() const { return static_cast<int>(desired_.rows()); }
  const Eigen::MatrixXd& desired_laplacian() const { return desired_; }
  const FormationErrorOptions& options() const { return options_; }

  // f_e at `positions` (2 x num_robots(), else std::invalid_argument). A non-finite position
  // gives NaN (callers such as a Ceres cost report a failed evaluation). With the normalised
  // Laplacian and all robots at one point, L_sym = I (see laplacian.hpp).
  double value(const PositionsRef& positions) const;

  // f_e and its gradient: column u of `gradient` (2 x num_robots(), else std::invalid_argument)
  // receives d f_e / d p_u. A non-finite position gives NaN in the value and the gradient. Where
  // f_e is not differentiable (normalised Laplacian, all robots at one point) the gradient is 0.
  double value_and_gradient(const PositionsRef& positions,
                            Eigen::Ref<Eigen::Matrix2Xd> gradient) const;

 private:
  struct DesiredLaplacian {
    Eigen::MatrixXd matrix;  // L*, already checked
  };
  FormationError(DesiredLaplacian desired, const FormationErrorOptions& options);

  using GradientRef = Eigen::Ref<Eigen::Matrix2Xd>;

  void check_size(Eigen::Index columns, const char* what) const;
  // Fills weights_ (lower triangle, so that the loops over v > u run down a column) and
  // degree_ from the positions multiplied by `scale`.
  void compute_weights(const PositionsRef& positions, double scale) const;
  // f_e, and its gradient into *gradient unless it is null.
  double evaluate(const PositionsRef& positions, GradientRef* gradient) const;
  double evaluate_plain(const PositionsRef& positions, GradientRef* gradient) const;
  double evaluate_normalized(const PositionsRef& positions, GradientRef* gradient) const;

  Eigen::MatrixXd desired_;  // L*
  FormationErrorOptions options_;

  // Workspace, sized at construction.
  mutable Eigen::MatrixXd weights_;          // w_uv at (v, u) for u < v
  mutable Eigen::VectorXd degree_;           // d_u
  mutable Eigen::VectorXd inv_sqrt_degree_;  // r_u
  mutable Eigen::VectorXd c_;                // c_u (normalised gradient)
  mutable Eigen::Matrix2Xd x_;               // W (p - mean) / s (normalised)
  mutable Eigen::Matrix2Xd h_;               // the pass's part of d f_e / d x (normalised)
};

}  // namespace react::formation
