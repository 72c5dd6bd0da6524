#include "react/core/trajectory.hpp"

#include <cassert>

namespace react {
namespace {

// Locates absolute time t on the trajectory: the piece index and the local time in it,
// clamped to [0, T_i] on the first and last piece.
struct PieceTime {
  std::size_t index;
  double local;
};

PieceTime locate(const PlannedTrajectory& trajectory, TimeNs t) {
  assert(!trajectory.pieces.empty());
  double remaining = to_seconds(t - trajectory.start_time);
  if (remaining <= 0.0) return {0, 0.0};
  const std::size_t last = trajectory.pieces.size() - 1;
  for (std::size_t i = 0; i < last; ++i) {
    const double duration = trajectory.pieces[i].duration;
    if (remaining < duration) return {i, remaining};
    remaining -= duration;
  }
  const double duration = trajectory.pieces[last].duration;
  return {last, remaining < duration ? remaining : duration};
}

}  // namespace

double PlannedTrajectory::total_duration() const {
  double sum = 0.0;
  for (const QuinticPiece& piece : pieces) sum += piece.duration;
  return sum;
}

TimeNs PlannedTrajectory::end_time() const { return start_time + from_seconds(total_duration()); }

Eigen::Vector2d PlannedTrajectory::position_at(TimeNs t) const {
  const PieceTime at = locate(*this, t);
  const double s = at.local;
  Eigen::Matrix<double, 6, 1> beta;
  beta << 1.0, s, s * s, s * s * s, s * s * s * s, s * s * s * s * s;
  return pieces[at.index].coefficients * beta;
}

Eigen::Vector2d PlannedTrajectory::velocity_at(TimeNs t) const {
  if (t < start_time || t > end_time()) return Eigen::Vector2d::Zero();
  const PieceTime at = locate(*this, t);
  const double s = at.local;
  Eigen::Matrix<double, 6, 1> dbeta;
  dbeta << 0.0, 1.0, 2.0 * s, 3.0 * s * s, 4.0 * s * s * s, 5.0 * s * s * s * s;
  return pieces[at.index].coefficients * dbeta;
}

Eigen::Vector2d PlannedTrajectory::acceleration_at(TimeNs t) const {
  if (t < start_time || t > end_time()) return Eigen::Vector2d::Zero();
  const PieceTime at = locate(*this, t);
  const double s = at.local;
  Eigen::Matrix<double, 6, 1> ddbeta;
  ddbeta << 0.0, 0.0, 2.0, 6.0 * s, 12.0 * s * s, 20.0 * s * s * s;
  return pieces[at.index].coefficients * ddbeta;
}

}  // namespace react
