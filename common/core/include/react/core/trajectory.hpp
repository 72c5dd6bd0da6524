#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "react/core/ids.hpp"
#include "react/core/time.hpp"

namespace react {

// One quintic piece p_i(t) = c_i^T beta(t), beta(t) = [1, t, ..., t^5]^T, t in [0, T_i]
// (paper Sec. IV-A). Row d of `coefficients` holds c0..c5 of dimension d (x, y).
struct QuinticPiece {
  double duration = 0.0;  // T_i [s]
  Eigen::Matrix<double, 2, 6> coefficients = Eigen::Matrix<double, 2, 6>::Zero();

  bool operator==(const QuinticPiece&) const = default;
};

// A robot's planned trajectory as broadcast on react/trajectory: a piecewise quintic that
// starts at an absolute time, so any robot evaluates it at the same global time tau
// (paper Sec. IV-C).
struct PlannedTrajectory {
  static constexpr std::size_t kMaxPieces = 64;
  // Longest total duration a valid trajectory may have [s] (a planning horizon is seconds).
  static constexpr double kMaxTotalDuration = 3600.0;

  RobotId robot_id = 0;
  std::uint64_t seq = 0;
  TimeNs stamp = 0;       // when it was planned
  TimeNs start_time = 0;  // absolute time of t = 0 of the first piece
  std::uint32_t formation_id = 0;
  std::vector<QuinticPiece> pieces;

  // Sum of the piece durations T_Sigma [s].
  double total_duration() const;
  // End of the last piece, absolute.
  TimeNs end_time() const;
  // Position and velocity at absolute time `t`; before the start the first point is held,
  // after the end the last point (velocity zero outside). Requires at least one piece.
  Eigen::Vector2d position_at(TimeNs t) const;
  Eigen::Vector2d velocity_at(TimeNs t) const;
  Eigen::Vector2d acceleration_at(TimeNs t) const;

  bool operator==(const PlannedTrajectory&) const = default;
};

}  // namespace react
