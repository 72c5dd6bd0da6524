#pragma once

#include <Eigen/Core>
#include <string_view>

// Graph-based formation description (paper Sec. II-A). The N robots are the vertices of a
// complete graph; the edge (u, v) carries the weight
//
//   w_uv = || W (p_u - p_v) ||_2^2 = a^2 (x_u - x_v)^2 + (y_u - y_v)^2,   W = diag(a, 1),
//
// so a > 1 makes longitudinal (x) deviations count more than lateral ones. From the adjacency
// A = [w_uv] and the degree matrix D = diag(d_1, ..., d_N), d_u = sum_v w_uv, come
//
//   the Laplacian                       L     = D - A,
//   the symmetrically normalised one    L_sym = I - D^{-1/2} A D^{-1/2},
//
// both symmetric, both functions of the relative positions p_u - p_v only. L has zero row sums;
// L_sym is invariant to the scale of the formation (w_uv and d_u scale alike) and its eigenvalues
// lie in [0, 2]. The paper's experiments use L_sym (Sec. V-B).
//
// Zero degrees: with a > 0, d_u = 0 only if every robot is at p_u, i.e. all robots coincide (or
// N = 1). D^{-1/2} is then taken as the pseudo-inverse (0 where d_u = 0), so L_sym = I: its
// diagonal is 1 in every configuration and no NaN ever appears. Internally L_sym is computed on
// positions rescaled to unit extent, so no degree under- or overflows for any finite input.
namespace react::formation {

// One column per robot: column u is p_u = [x_u, y_u]^T (any frame: only differences matter).
using Positions = Eigen::Matrix2Xd;
// Read-only view of positions (a Positions, a block of one, or an Eigen::Map of a buffer).
using PositionsRef = Eigen::Ref<const Eigen::Matrix2Xd>;

// Which Laplacian the formation error f_e is built from (planner.yaml formation.laplacian).
enum class LaplacianKind {
  kNormalized,  // "normalized": L_sym, scale-free (the paper's choice in Sec. V-B)
  kPlain,       // "plain": L = D - A
};

// "normalized" or "plain".
std::string_view to_string(LaplacianKind kind);

// w_uv = ||W (p_u - p_v)||^2 with W = diag(a, 1).
inline double edge_weight(const Eigen::Vector2d& p_u, const Eigen::Vector2d& p_v, double a) {
  const double dx = a * (p_u.x() - p_v.x());
  const double dy = p_u.y() - p_v.y();
  return dx * dx + dy * dy;
}

// max(a (x_max - x_min), y_max - y_min): the extent of W p, the scale by which L_sym is computed
// (0 for fewer than two robots or all at one point; NaN if a position is not finite).
double weighted_extent(const PositionsRef& positions, double a);

// The functions below throw std::invalid_argument unless a is finite and > 0. A non-finite
// position makes the result non-finite (normalized_laplacian: all NaN). They allocate their
// result: use FormationError for repeated evaluation.

// A = [w_uv] (zero diagonal), N x N.
Eigen::MatrixXd adjacency(const PositionsRef& positions, double a);

// L = D - A.
Eigen::MatrixXd laplacian(const PositionsRef& positions, double a);

// L_sym = I - D^{-1/2} A D^{-1/2}, with the zero-degree convention above.
Eigen::MatrixXd normalized_laplacian(const PositionsRef& positions, double a);

// laplacian() or normalized_laplacian() according to `kind`.
Eigen::MatrixXd laplacian(const PositionsRef& positions, double a, LaplacianKind kind);

}  // namespace react::formation
