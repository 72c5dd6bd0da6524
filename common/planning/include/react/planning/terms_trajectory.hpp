#pragma once

#include <Eigen/Core>
#include <array>

#include "react/core/time.hpp"
#include "react/core/trajectory.hpp"

// Another robot's planned trajectory, copied into fixed storage and evaluated at the ego
// trajectory's sample time tau (paper Sec. IV-C: p_l(tau_j) at the same global timestamp).
namespace react::planning {

class TimedTrajectory {
 public:
  static constexpr int kMaxPieces = static_cast<int>(PlannedTrajectory::kMaxPieces);

  // Copies `trajectory` (no allocation). `reference_time` is the absolute start time of the ego
  // trajectory, so that tau = 0 is the global time `reference_time`; the offset between the two
  // starts is taken from the integer difference, then converted to seconds (exact to 1 ns).
  // Returns false, and leaves the object invalid, unless the trajectory has 1..kMaxPieces pieces
  // with finite durations >= 0, a total duration <= PlannedTrajectory::kMaxTotalDuration and
  // finite coefficients.
  bool assign(const PlannedTrajectory& trajectory, TimeNs reference_time);
  void clear() { pieces_ = 0; }
  bool valid() const { return pieces_ > 0; }

  // Position and velocity at global time reference_time + tau [s], with the conventions of
  // PlannedTrajectory::position_at / velocity_at: before the start the first point is held,
  // after the end the last one, and the velocity is zero outside (also at exactly the end).
  // Evaluated in double-precision time (not rounded to whole nanoseconds), so that it is smooth
  // in tau. Requires valid().
  void evaluate(double tau, Eigen::Vector2d& position, Eigen::Vector2d& velocity) const;

  // A box that holds every position evaluate() can return (at any tau): the bounds of each
  // piece's Bernstein control points (the convex-hull property), so that a term whose penalty
  // vanishes beyond a distance can skip this robot without evaluating it. Requires valid().
  const Eigen::Vector2d& lower_bound() const { return lower_; }
  const Eigen::Vector2d& upper_bound() const { return upper_; }

 private:
  double offset_ = 0.0;  // start_time - reference_time [s]
  double total_ = 0.0;   // T_Sigma [s]
  int pieces_ = 0;
  std::array<double, kMaxPieces> begin_{};     // start of piece i relative to start_time [s]
  std::array<double, kMaxPieces> duration_{};  // T_i
  std::array<Eigen::Matrix<double, 2, 6>, kMaxPieces> coefficients_{};
  Eigen::Vector2d lower_ = Eigen::Vector2d::Zero();
  Eigen::Vector2d upper_ = Eigen::Vector2d::Zero();
};

}  // namespace react::planning
