#include "react/core/trajectory.hpp"

#include <gtest/gtest.h>

namespace react {
namespace {

// Two pieces: x(t) = t on [0, 1], then x(t) = 1 + 2t on [0, 0.5]; y(t) = 3 throughout.
PlannedTrajectory two_piece_line() {
  PlannedTrajectory trajectory;
  trajectory.start_time = from_seconds(10.0);
  QuinticPiece first;
  first.duration = 1.0;
  first.coefficients(0, 1) = 1.0;
  first.coefficients(1, 0) = 3.0;
  QuinticPiece second;
  second.duration = 0.5;
  second.coefficients(0, 0) = 1.0;
  second.coefficients(0, 1) = 2.0;
  second.coefficients(1, 0) = 3.0;
  trajectory.pieces = {first, second};
  return trajectory;
}

TEST(PlannedTrajectory, EvaluatesEachPieceInItsLocalTime) {
  const PlannedTrajectory trajectory = two_piece_line();
  EXPECT_DOUBLE_EQ(trajectory.total_duration(), 1.5);
  EXPECT_EQ(trajectory.end_time(), from_seconds(11.5));
  EXPECT_TRUE(trajectory.position_at(from_seconds(10.5)).isApprox(Eigen::Vector2d(0.5, 3.0)));
  EXPECT_TRUE(trajectory.position_at(from_seconds(11.25)).isApprox(Eigen::Vector2d(1.5, 3.0)));
  EXPECT_TRUE(trajectory.velocity_at(from_seconds(10.5)).isApprox(Eigen::Vector2d(1.0, 0.0)));
  EXPECT_TRUE(trajectory.velocity_at(from_seconds(11.25)).isApprox(Eigen::Vector2d(2.0, 0.0)));
}

TEST(PlannedTrajectory, AccelerationOfAQuadratic) {
  PlannedTrajectory t;
  QuinticPiece piece;
  piece.duration = 2.0;
  piece.coefficients(1, 2) = 1.5;  // y(t) = 1.5 t^2
  t.pieces = {piece};
  EXPECT_TRUE(t.acceleration_at(from_seconds(1.0)).isApprox(Eigen::Vector2d(0.0, 3.0)));
  EXPECT_TRUE(t.acceleration_at(from_seconds(3.0)).isZero());
}

TEST(PlannedTrajectory, HoldsFirstAndLastPointOutsideItsSpan) {
  const PlannedTrajectory trajectory = two_piece_line();
  EXPECT_TRUE(trajectory.position_at(from_seconds(5.0)).isApprox(Eigen::Vector2d(0.0, 3.0)));
  EXPECT_TRUE(trajectory.position_at(from_seconds(20.0)).isApprox(Eigen::Vector2d(2.0, 3.0)));
  EXPECT_TRUE(trajectory.velocity_at(from_seconds(5.0)).isZero());
  EXPECT_TRUE(trajectory.velocity_at(from_seconds(20.0)).isZero());
}

}  // namespace
}  // namespace react
