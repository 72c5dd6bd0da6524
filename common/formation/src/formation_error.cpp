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
// Computed on positions scaled by 1/s (s = weighted_extent): f_e is scale-invariant, so
// f_e(p) = f_e(p / s) and d f_e / d p = (1/s) (d f_e / d p~) at p~ = p / s.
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
  compute_weights(positions, scale);
  // Every degree is >= 1/4 at unit extent (N >= 2 here).
  inv_sqrt_degree_ = degree_.cwiseSqrt().cwiseInverse();
  c_.setZero();
  for (Eigen::Index u = 0; u < n; ++u) {
    for (Eigen::Index v = u + 1; v < n; ++v) {
      const double s_uv = weights_(v, u) * (inv_sqrt_degree_(u) * inv_sqrt_degree_(v));
      const double e_uv = -s_uv - desired_(v, u);
      f += 2.0 * e_uv * e_uv;
      const double m_uv_s_uv = -2.0 * e_uv * s_uv;
      c_(u) += m_uv_s_uv;
      c_(v) += m_uv_s_uv;
    }
  }
  if (gradient == nullptr) {
    return f;
  }
  c_.array() *= inv_sqrt_degree_.array().square();
  const double a2 = options_.a * options_.a;
  for (Eigen::Index u = 0; u < n; ++u) {
    for (Eigen::Index v = u + 1; v < n; ++v) {
      const double r_uv = inv_sqrt_degree_(u) * inv_sqrt_degree_(v);
      const double m_uv = 2.0 * (weights_(v, u) * r_uv + desired_(v, u));  // -2 E_uv
      const double g_uv = 2.0 * m_uv * r_uv - c_(u) - c_(v);
      // d w~_uv / d p_u = 2 W^2 (p~_u - p~_v) / s, with p~ = p / s.
      const double gx = 2.0 * g_uv * a2 * (scale * (positions(0, u) - positions(0, v))) * scale;
      const double gy = 2.0 * g_uv * (scale * (positions(1, u) - positions(1, v))) * scale;
      (*gradient)(0, u) += gx;
      (*gradient)(1, u) += gy;
      (*gradient)(0, v) -= gx;
      (*gradient)(1, v) -= gy;
    }
  }
  return f;
}

}  // namespace react::formation
