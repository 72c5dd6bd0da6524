#include "react/planning/terms_trajectory.hpp"

#include <cassert>
#include <cmath>

namespace react::planning {
namespace {

// Grows [lower, upper] by the Bernstein control points of p(t) = sum_k c_k t^k on [0, T]: with
// a_k = c_k T^k, b_j = sum_{k <= j} binom(j, k) / binom(5, k) a_k, and the curve lies in their
// convex hull.
void grow_by_piece(const Eigen::Matrix<double, 2, 6>& c, double duration, Eigen::Vector2d& lower,
                   Eigen::Vector2d& upper) {
  static constexpr double kBinomial[6][6] = {{1, 0, 0, 0, 0, 0}, {1, 1, 0, 0, 0, 0},
                                             {1, 2, 1, 0, 0, 0}, {1, 3, 3, 1, 0, 0},
                                             {1, 4, 6, 4, 1, 0}, {1, 5, 10, 10, 5, 1}};
  Eigen::Matrix<double, 2, 6> a;
  double power = 1.0;
  for (int k = 0; k < 6; ++k) {
    a.col(k) = c.col(k) * power;
    power *= duration;
  }
  for (int j = 0; j < 6; ++j) {
    Eigen::Vector2d b = Eigen::Vector2d::Zero();
    for (int k = 0; k <= j; ++k) b += kBinomial[j][k] / kBinomial[5][k] * a.col(k);
    lower = lower.cwiseMin(b);
    upper = upper.cwiseMax(b);
  }
}

}  // namespace

bool TimedTrajectory::assign(const PlannedTrajectory& trajectory, TimeNs reference_time) {
  pieces_ = 0;
  const std::size_t count = trajectory.pieces.size();
  if (count == 0 || count > PlannedTrajectory::kMaxPieces) return false;
  double begin = 0.0;
  for (std::size_t i = 0; i < count; ++i) {
    const QuinticPiece& piece = trajectory.pieces[i];
    if (!std::isfinite(piece.duration) || piece.duration < 0.0) return false;
    if (!piece.coefficients.allFinite()) return false;
    begin_[i] = begin;
    duration_[i] = piece.duration;
    coefficients_[i] = piece.coefficients;
    begin += piece.duration;
  }
  if (!(begin <= PlannedTrajectory::kMaxTotalDuration)) return false;
  total_ = begin;
  offset_ = to_seconds(trajectory.start_time - reference_time);
  lower_ = upper_ = coefficients_[0].col(0);
  for (std::size_t i = 0; i < count; ++i)
    grow_by_piece(coefficients_[i], duration_[i], lower_, upper_);
  // Widened by rounding's reach (evaluate() sums the monomials in another order).
  const Eigen::Vector2d slack =
      1e-9 * (Eigen::Vector2d::Ones() + lower_.cwiseAbs().cwiseMax(upper_.cwiseAbs()));
  lower_ -= slack;
  upper_ += slack;
  if (!lower_.allFinite() || !upper_.allFinite()) return false;
  pieces_ = static_cast<int>(count);
  return true;
}

void TimedTrajectory::evaluate(double tau, Eigen::Vector2d& position,
                               Eigen::Vector2d& velocity) const {
  assert(valid());
  const double s = tau - offset_;
  if (!(s > 0.0)) {  // before the start (or NaN): the first point, at rest
    position = coefficients_[0].col(0);
    velocity.setZero();
    return;
  }
  const int last = pieces_ - 1;
  if (s >= total_) {  // after the end: the last point, at rest
    const Eigen::Matrix<double, 2, 6>& c = coefficients_[static_cast<std::size_t>(last)];
    const double t = duration_[static_cast<std::size_t>(last)];
    position =
        ((((c.col(5) * t + c.col(4)) * t + c.col(3)) * t + c.col(2)) * t + c.col(1)) * t + c.col(0);
    velocity.setZero();
    return;
  }
  int i = 0;
  while (i < last && s >= begin_[static_cast<std::size_t>(i + 1)]) ++i;
  const auto index = static_cast<std::size_t>(i);
  double t = s - begin_[index];
  if (t > duration_[index]) t = duration_[index];
  const Eigen::Matrix<double, 2, 6>& c = coefficients_[index];
  position =
      ((((c.col(5) * t + c.col(4)) * t + c.col(3)) * t + c.col(2)) * t + c.col(1)) * t + c.col(0);
  velocity =
      (((5.0 * c.col(5) * t + 4.0 * c.col(4)) * t + 3.0 * c.col(3)) * t + 2.0 * c.col(2)) * t +
      c.col(1);
}

}  // namespace react::planning
