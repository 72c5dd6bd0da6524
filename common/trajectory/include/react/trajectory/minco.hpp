#pragma once

#include <Eigen/Core>
#include <vector>

#include "react/core/result.hpp"
#include "react/core/trajectory.hpp"
#include "react/trajectory/banded_lu.hpp"

// MINCO for s = 3 (minimum jerk) in the plane: the trajectory class T_MINCO of paper Sec. IV-A
// with m = 2 and quintic pieces p_i(t) = c_i^T beta(t), beta(t) = [1, t, ..., t^5]^T,
// t in [0, T_i], i = 1..M. c = M(q, T) is the unique minimum-jerk trajectory through the M - 1
// intermediate points q with piece durations T, starting at head = (p0, v0, a0) and ending at
// tail = (pf, vf, af).
//
// Coefficients c (6M x 2): row 6i + k is c_{i,k}^T (the t^k coefficient of piece i, 0-based,
// columns x and y). They solve the 6M x 6M linear system A(T) c = b(q, head, tail), row order:
//   rows 0..2:              p_0(0) = p0, p_0'(0) = v0, p_0''(0) = a0
//   junction j = 0..M-2, rows 6j+3 .. 6j+8:
//     6j+3  p_j(T_j) = q_j                        (interior point fixed)
//     6j+4  p_j'''(T_j) - p_{j+1}'''(0) = 0        (jerk continuity)
//     6j+5  p_j''''(T_j) - p_{j+1}''''(0) = 0      (snap continuity)
//     6j+6  p_j(T_j) - p_{j+1}(0) = 0              (position continuity)
//     6j+7  p_j'(T_j) - p_{j+1}'(0) = 0            (velocity continuity)
//     6j+8  p_j''(T_j) - p_{j+1}''(0) = 0          (acceleration continuity)
//   rows 6M-3..6M-1:        p_{M-1}(T) = pf, p_{M-1}'(T) = vf, p_{M-1}''(T) = af
// This order puts a structurally non-zero entry on every diagonal (T^3, 24T, 120T, -1, -1, -2,
// and T^3, 4T^3, 20T^3 for the tail) and makes A banded with 6 sub-diagonals and 5
// super-diagonals (bandwidth 12). It is factorised by BandedLu without pivoting in
// O(6M * 6 * 5) and solved in O(M). No pivoting is used: the first pivot block (rows 3..5 on
// c_{0,3..5}) has determinant 864 T_0^5 > 0, and each later block is the same local
// interpolation problem fed by the previous piece's end state, so for positive durations the
// pivots scale like powers of T_i instead of cancelling. This is an argument, not a proof; it is
// backed by tests (conditions met to 1e-9 relative for durations in [0.2, 3] s, to 1e-7 from
// 0.01 s to 100 s, M up to 1000). Mixing very short and very long pieces in one trajectory loses
// accuracy as with any monomial basis (measured: duration ratio 1e3 -> ~1e-9, 1e4 -> ~1e-8,
// 1e5 -> ~1e-6 relative).
//
// Gradients. J = sum_i int_0^{T_i} ||p_i'''(t)||^2 dt has a closed form in c and T. For a cost
// K(c, T) with partials G_c = dK/dc and g_T = dK/dT (at fixed c), the adjoint
// lambda = A^{-T} G_c gives dK/dq_j = lambda row 6j+3, dK/d(tail) = lambda rows 6M-3..6M-1 and
// dK/dT_i = g_T,i - lambda^T (dA/dT_i) c, where (dA/dT_i) c only touches the rows evaluating
// piece i at T_i: each such row's derivative is the next derivative of p_i at T_i.
//
// Pure and deterministic. reset() allocates everything; generate(), evaluation, energy and
// gradient propagation do not allocate once their output arguments have the right size.
namespace react::trajectory {

// Columns: position, velocity, acceleration.
using BoundaryState = Eigen::Matrix<double, 2, 3>;

class MincoS3 {
 public:
  // Largest number of pieces reset() accepts (keeps 6M far from int overflow).
  static constexpr int kMaxPieces = 1'000'000;

  MincoS3() = default;

  // Fixes the boundary states and the number of pieces M and sizes every buffer. An error if
  // pieces < 1 or > kMaxPieces or head/tail contain a non-finite number. Clears any trajectory.
  react::Result<bool> reset(const BoundaryState& head, const BoundaryState& tail, int pieces);
  // Replaces the terminal state (e.g. when the goal moves) without resizing. Clears the
  // trajectory until the next generate(). An error if tail is not finite.
  react::Result<bool> set_tail(const BoundaryState& tail);

  // Computes c = M(q, T): q is 2 x (M - 1) intermediate points, T has M durations. An error
  // (and no trajectory until the next successful call) if reset() was not called, the sizes do
  // not match, q is not finite, a duration is not finite or not positive, or the result is not
  // finite (durations far too long).
  react::Result<bool> generate(const Eigen::Ref<const Eigen::Matrix2Xd>& q,
                               const Eigen::Ref<const Eigen::VectorXd>& durations);

  // True after a successful generate() (and until reset()/set_tail()).
  bool has_trajectory() const { return generated_; }
  int pieces() const { return pieces_; }
  const BoundaryState& head() const { return head_; }
  const BoundaryState& tail() const { return tail_; }
  // 6M x 2, layout above.
  const Eigen::MatrixX2d& coefficients() const { return c_; }
  const Eigen::VectorXd& durations() const { return durations_; }
  // T_Sigma.
  double total_duration() const { return total_; }

  // Derivative `order` (0 position, 1 velocity, 2 acceleration, 3 jerk, 4 snap, 5 crackle;
  // higher orders are exactly zero) at global time t from the trajectory start, t clamped to
  // [0, T_Sigma] (so outside it the boundary values are held: the value at 0 or T_Sigma). NaN
  // if there is no trajectory, t is NaN or order < 0. O(log M), no allocation.
  Eigen::Vector2d evaluate(double t, int order) const;
  // The same on piece i (0-based) at local time t, clamped to [0, T_i]; NaN if i is out of
  // range (or as above).
  Eigen::Vector2d evaluate_piece(int piece, double t, int order) const;

  // Jerk energy J in closed form; NaN without a trajectory.
  double energy() const;
  // dJ/dc (6M x 2, resized) and dJ/dT at fixed c (M, resized); NaN without a trajectory.
  void energy_gradient_c(Eigen::MatrixX2d& grad_c) const;
  void energy_gradient_T(Eigen::VectorXd& grad_T) const;

  // Back-propagation through c = M(q, T). grad_c = dK/dc (6M x 2), grad_T = dK/dT at fixed c
  // (M). Writes grad_q = dK/dq (2 x (M-1), resized), total_grad_T = dK/dT including dc/dT (M,
  // resized; may be the same object as grad_T) and, if given, grad_tail = dK/d(tail) (columns
  // position, velocity, acceleration). An error if there is no trajectory or sizes mismatch.
  // Uses a buffer held by the object: O(M), no allocation.
  react::Result<bool> propagate_gradient(const Eigen::Ref<const Eigen::MatrixX2d>& grad_c,
                                         const Eigen::Ref<const Eigen::VectorXd>& grad_T,
                                         Eigen::Matrix2Xd& grad_q, Eigen::VectorXd& total_grad_T,
                                         BoundaryState* grad_tail = nullptr);

  // The pieces in react::PlannedTrajectory's layout (row 0 = x c0..c5, row 1 = y c0..c5);
  // `pieces` is resized (empty without a trajectory). The second form allocates the vector.
  void to_pieces(std::vector<QuinticPiece>& pieces) const;
  std::vector<QuinticPiece> to_pieces() const;

 private:
  int pieces_ = 0;
  bool generated_ = false;
  BoundaryState head_ = BoundaryState::Zero();
  BoundaryState tail_ = BoundaryState::Zero();
  Eigen::MatrixX2d c_;         // coefficients, 6M x 2
  Eigen::VectorXd durations_;  // M
  Eigen::VectorXd starts_;     // M + 1 cumulative start times, starts_(M) = T_Sigma
  double total_ = 0.0;
  BandedLu system_;           // A(T), factorised by generate()
  Eigen::MatrixX2d adjoint_;  // lambda, 6M x 2, scratch of propagate_gradient()
};

}  // namespace react::trajectory
