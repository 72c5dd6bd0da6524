#include "react/formation/laplacian.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace react::formation {
namespace {

void check_a(double a) {
  if (!std::isfinite(a) || a <= 0.0) {
    throw std::invalid_argument("formation: a of W = diag(a, 1) must be finite and > 0, got " +
                                std::to_string(a));
  }
}

}  // namespace

std::string_view to_string(LaplacianKind kind) {
  switch (kind) {
    case LaplacianKind::kNormalized:
      return "normalized";
    case LaplacianKind::kPlain:
      return "plain";
  }
  return "invalid";
}

double weighted_extent(const PositionsRef& positions, double a) {
  if (positions.cols() < 2) {
    return 0.0;
  }
  if (!positions.allFinite()) {
    return std::numeric_limits<double>::quiet_NaN();
  }
  const Eigen::Vector2d extent = positions.rowwise().maxCoeff() - positions.rowwise().minCoeff();
  return std::max(a * extent.x(), extent.y());
}

Eigen::MatrixXd adjacency(const PositionsRef& positions, double a) {
  check_a(a);
  const Eigen::Index n = positions.cols();
  Eigen::MatrixXd result = Eigen::MatrixXd::Zero(n, n);
  for (Eigen::Index u = 0; u < n; ++u) {
    for (Eigen::Index v = u + 1; v < n; ++v) {
      result(u, v) = result(v, u) = edge_weight(positions.col(u), positions.col(v), a);
    }
  }
  return result;
}

Eigen::MatrixXd laplacian(const PositionsRef& positions, double a) {
  Eigen::MatrixXd result = -adjacency(positions, a);
  result.diagonal() = -result.rowwise().sum();  // D: the diagonal of -A is zero
  return result;
}

Eigen::MatrixXd normalized_laplacian(const PositionsRef& positions, double a) {
  check_a(a);
  const Eigen::Index n = positions.cols();
  Eigen::MatrixXd result = Eigen::MatrixXd::Identity(n, n);
  const double extent = weighted_extent(positions, a);
  if (std::isnan(extent)) {
    result.setConstant(std::numeric_limits<double>::quiet_NaN());
    return result;
  }
  if (extent == 0.0) {
    return result;  // all robots at one point: D = 0, L_sym = I
  }
  // L_sym is scale-invariant: compute it on positions scaled to unit extent, where every degree
  // is >= 1/4 (each robot is at least half the extent away from some other robot).
  const Positions scaled = positions / extent;
  const Eigen::MatrixXd weights = adjacency(scaled, a);
  const Eigen::VectorXd inv_sqrt_degree = weights.rowwise().sum().cwiseSqrt().cwiseInverse();
  for (Eigen::Index u = 0; u < n; ++u) {
    for (Eigen::Index v = u + 1; v < n; ++v) {
      // Exactly symmetric: the same product for (u, v) and (v, u).
      result(u, v) = result(v, u) = -weights(u, v) * (inv_sqrt_degree(u) * inv_sqrt_degree(v));
    }
  }
  return result;
}

Eigen::MatrixXd laplacian(const PositionsRef& positions, double a, LaplacianKind kind) {
  return kind == LaplacianKind::kPlain ? laplacian(positions, a)
                                       : normalized_laplacian(positions, a);
}

}  // namespace react::formation
