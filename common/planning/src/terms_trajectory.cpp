#include "react/planning/terms_trajectory.hpp"

#include <cassert>
#include <cmath>

namespace react::planning {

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
