#include "react/formation/formation_error.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

namespace react::formation {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

void check_options(const FormationErrorOptions& options) {
  if (!std::isfinite(options.a) || options.a <= 0.0) {
    throw std::invalid_argument("FormationError: a of W = diag(a, 1) must be finite and > 0, got " +
                                std::to_string(options.a));
  }
  if (options.kind != LaplacianKind::kPlain && options.kind != LaplacianKind::kNormalized) {
    throw std::invalid_argument("FormationError: unknown LaplacianKind");
  }
}

Eigen::MatrixXd desired_from_positions(const PositionsRef& desired_positions,
                                       const FormationErrorOptions& options) {
  check_options(options);
  if (desired_positions.cols() == 0) {
    throw std::invalid_argument("FormationError: the desired formation has no robots");
  }
  if (!desired_positions.allFinite()) {
    throw std::invalid_argument("FormationError: a desired position is not finite");
  }
  return laplacian(desired_positions, options.a, options.kind);
}

// The pass over the pairs u < v of evaluate_normalized() on raw column-major storage (x: 2 x n,
// desired: n x n), with accumulators in registers: returns sum 2 E_uv^2 and, with kGradient, adds
// M_uv S_uv to c_u and c_v and the 2 M_uv r_u r_v dw_uv / dx part of the gradient to h (2 x n).
template <bool kGradient>
double pair_pass(Eigen::Index n, const double* x, const double* r, const double* desired, double* c,
                 double* h) {
  double f = 0.0;
  for (Eigen::Index u = 0; u < n; ++u) {
    const double r_u = r[u];
    const double xu = x[2 * u];
    const double yu = x[2 * u + 1];
    const double* desired_u = desired + u * n;  // column u: L*_vu
    double c_u = 0.0, hx = 0.0, hy = 0.0;
    for (Eigen::Index v = u + 1; v < n; ++v) {
      const double dx = xu - x[2 * v];
      const double dy = yu - x[2 * v + 1];
      const double r_uv = r_u * r[v];
      const double s_uv = (dx * dx + dy * dy) * r_uv;
      const double e_uv = -s_uv - desired_u[v];
      f += 2.0 * e_uv * e_uv;
      if constexpr (kGradient) {
        const double m_s = -2.0 * e_uv * s_uv;  // M_uv S_uv
        c_u += m_s;
        c[v] += m_s;
        const double t = -8.0 * e_uv * r_uv;  // 2 M_uv r_u r_v times dw/dx_u = 2 (x_u - x_v)
        hx += t * dx;
        hy += t * dy;
        h[2 * v] -= t * dx;
        h[2 * v + 1] -= t * dy;
      }
    }
    if constexpr (kGradient) {
      c[u] += c_u;
      h[2 * u] += hx;
      h[2 * u + 1] += hy;
    }
  }
  return f;
}

}  // namespace

FormationError::FormationError(const PositionsRef& desired_positions,
                               const FormationErrorOptions& options)
    : FormationError(DesiredLaplacian{desired_from_positions(desired_positions, options)},
                     options) {}

FormationError FormationError::from_laplacian(const Eigen::MatrixXd& desired_laplacian,
                                              const FormationErrorOptions& options) {
  check_options(options);
  if (desired_laplacian.rows() == 0 || desired_laplacian.rows() != desired_laplacian.cols()) {
    throw std::invalid_argument(
        "FormationError: the desired Laplacian must be square and non-empty");
  }
  if (!desired_laplacian.allFinite()) {
    throw std::invalid_argument("FormationError: the desired Laplacian is not finite");
  }
  const double tolerance = 1e-9 * (1.0 + desired_laplacian.cwiseAbs().maxCoeff());
  if ((desired_laplacian - desired_laplacian.transpose()).cwiseAbs().maxCoeff() > tolerance) {
    throw std::invalid_argument("FormationError: the desired Laplacian is not symmetric");
  }
  // Exactly symmetric, so that E = L - L* is and the gradient formula holds.
  const Eigen::MatrixXd symmetric = 0.5 * (desired_laplacian + desired_laplacian.transpose());
  return FormationError(DesiredLaplacian{symmetric}, options);
}

FormationError::FormationError(DesiredLaplacian desired, const FormationErrorOptions& options)
    : desired_(std::move(desired.matrix)), options_(options) {
  const Eigen::Index n = desired_.rows();
  weights_.setZero(n, n);
  degree_.setZero(n);
  inv_sqrt_degree_.setZero(n);
  c_.setZero(n);
  x_.setZero(2, n);
  h_.setZero(2, n);
}

void FormationError::check_size(Eigen::Index columns, const char* what) const {
  if (columns != desired_.cols()) {
    throw std::invalid_argument(std::string("FormationError: ") + what + " has " +
                                std::to_string(columns) + " columns, the formation " +
                                std::to_string(desired_.cols()) + " robots");
  }
}

double FormationError::value(const PositionsRef& positions) const {
  check_size(positions.cols(), "positions");
  return evaluate(positions, nullptr);
}

double FormationError::value_and_gradient(const PositionsRef& positions,
                                          Eigen::Ref<Eigen::Matrix2Xd> gradient) const {
  check_size(positions.cols(), "positions");
  check_size(gradient.cols(), "gradient");
  return evaluate(positions, &gradient);
}

double FormationError::evaluate(const PositionsRef& positions, GradientRef* gradient) const {
  if (!positions.allFinite()) {
    if (gradient != nullptr) {
      gradient->setConstant(kNaN);
    }
    return kNaN;
  }
  if (gradient != nullptr) {
    gradient->setZero();
  }
  return options_.kind == LaplacianKind::kPlain ? evaluate_plain(positions, gradient)
                                                : evaluate_normalized(positions, gradient);
}

void FormationError::compute_weights(const PositionsRef& positions, double scale) const {
  const Eigen::Index n = positions.cols();
  const double a = options_.a;
  degree_.setZero();
  for (Eigen::Index u = 0; u < n; ++u) {
    for (Eigen::Index v = u + 1; v < n; ++v) {
      const double dx = a * scale * (positions(0, u) - positions(0, v));
      const double dy = scale * (positions(1, u) - positions(1, v));
      const double w = dx * dx + dy * dy;  // w_uv = ||W (p_u - p_v)||^2
      weights_(v, u) = w;
      degree_(u) += w;
      degree_(v) += w;
    }
  }
}

// Plain Laplacian: L_uv = -w_uv (u != v), L_uu = d_u; E = L - L*.
//   f_e = sum_u (d_u - L*_uu)^2 + 2 sum_{u<v} (w_uv + L*_uv)^2
//   df_e = sum_{u<v} G_uv dw_uv,  G_uv = 2 (E_uu + E_vv - 2 E_uv)
double FormationError::evaluate_plain(const PositionsRef& positions, GradientRef* gradient) const {
  const Eigen::Index n = positions.cols();
  compute_weights(positions, 1.0);
  double f = 0.0;
  for (Eigen::Index u = 0; u < n; ++u) {
    const double e_uu = degree_(u) - desired_(u, u);
    f += e_uu * e_uu;
  }
  const double a2 = options_.a * options_.a;
  for (Eigen::Index u = 0; u < n; ++u) {
    const double e_uu = degree_(u) - desired_(u, u);
    for (Eigen::Index v = u + 1; v < n; ++v) {
      const double e_uv = -weights_(v, u) - desired_(v, u);
      f += 2.0 * e_uv * e_uv;
      if (gradient != nullptr) {
        const double e_vv = degree_(v) - desired_(v, v);
        const double g_uv = 2.0 * (e_uu + e_vv - 2.0 * e_uv);
        // d w_uv / d p_u = 2 W^2 (p_u - p_v) = -d w_uv / d p_v
        const double gx = 2.0 * g_uv * a2 * (positions(0, u) - positions(0, v));
        const double gy = 2.0 * g_uv * (positions(1, u) - positions(1, v));
        (*gradient)(0, u) += gx;
        (*gradient)(1, u) += gy;
        (*gradient)(0, v) -= gx;
        (*gradient)(1, v) -= gy;
      }
    }
  }
  return f;
}

// Normalised Laplacian: L_sym,uv = -S_uv (u != v), S_uv = w_uv r_u r_v, r_u = d_u^{-1/2};
// L_sym,uu = 1. With E = L_sym - L* and M_uv = d f_e / d S_uv = -2 E_uv:
//   d S_uv = r_u r_v dw_uv + w_uv r_v dr_u + w_uv r_u dr_v,   dr_u = -r_u^3 / 2 dd_u,
//   dd_u = sum_v dw_uv,
// which sums (over ordered pairs, M symmetric) to
//   df_e = sum_{u<v} G_uv dw_uv,  G_uv = 2 M_uv r_u r_v - c_u - c_v,  c_u = r_u^2 sum_v M_uv S_uv.
// Computed on x_u = W (p_u - mean) / s (s = weighted_extent): f_e is invariant to translation
// and scale, so f_e(p) = f_e(x) and d f_e / d p_u = W / s (d f_e / d x_u).
//
// One pass over the pairs, O(N) around it. With w_uv = |x_u - x_v|^2, S = sum x, Q = sum |x|^2:
//   d_u = sum_v w_uv = N |x_u|^2 - 2 x_u . S + Q                        (before the pass)
//   sum_v (c_u + c_v) dw_uv / dx_u = 2 [c_u (N x_u - S) + C x_u - P],  C = sum c, P = sum c x
// so only the 2 M_uv r_u r_v part of G_uv needs the pass, which also accumulates c.
double FormationError::evaluate_normalized(const PositionsRef& positions,
                                           GradientRef* gradient) const {
  const Eigen::Index n = positions.cols();
  double f = 0.0;
  for (Eigen::Index u = 0; u < n; ++u) {
    const double e_uu = 1.0 - desired_(u, u);
    f += e_uu * e_uu;
  }
  const double extent = weighted_extent(positions, options_.a);
  if (extent == 0.0) {
    // All robots at one point (or N = 1): L_sym = I, S = 0; f_e is not differentiable here
    // (N >= 2) and the gradient is left at 0.
    for (Eigen::Index u = 0; u < n; ++u) {
      for (Eigen::Index v = u + 1; v < n; ++v) {
        f += 2.0 * desired_(v, u) * desired_(v, u);
      }
    }
    return f;
  }
  const double scale = 1.0 / extent;
  const Eigen::Vector2d w_scale(options_.a * scale, scale);
  const Eigen::Vector2d mean = positions.rowwise().mean();
  x_ = (positions.colwise() - mean).array().colwise() * w_scale.array();
  const Eigen::Vector2d sum_x = x_.rowwise().sum();
  const double sum_sq = x_.squaredNorm();
  const auto nd = static_cast<double>(n);
  for (Eigen::Index u = 0; u < n; ++u) {
    // Every degree is >= 1/4 at unit extent (N >= 2 here).
    const double degree = nd * x_.col(u).squaredNorm() - 2.0 * x_.col(u).dot(sum_x) + sum_sq;
    inv_sqrt_degree_(u) = 1.0 / std::sqrt(degree);
  }
  if (gradient == nullptr) {
    return f + pair_pass<false>(n, x_.data(), inv_sqrt_degree_.data(), desired_.data(), nullptr,
                                nullptr);
  }
  c_.setZero();
  h_.setZero();
  f +=
      pair_pass<true>(n, x_.data(), inv_sqrt_degree_.data(), desired_.data(), c_.data(), h_.data());
  c_.array() *= inv_sqrt_degree_.array().square();
  const double sum_c = c_.sum();
  const Eigen::Vector2d sum_cx = x_ * c_;
  for (Eigen::Index u = 0; u < n; ++u) {
    const Eigen::Vector2d x_u = x_.col(u);
    const Eigen::Vector2d grad_x =
        h_.col(u) - 2.0 * (c_(u) * (nd * x_u - sum_x) + sum_c * x_u - sum_cx);
    gradient->col(u) = grad_x.cwiseProduct(w_scale);
  }
  return f;
}

}  // namespace react::formation
