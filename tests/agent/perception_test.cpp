// mask_robot_returns: the LiDAR returns of other robots' bodies leave the planner's points.

#include "react/agent/perception.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace react::agent {
namespace {

RobotState moving_robot(RobotId id, Eigen::Vector2d rear_axle, TimeNs stamp) {
  RobotState state;
  state.robot_id = id;
  state.stamp = stamp;
  state.pose.position = rear_axle;
  state.pose.heading = 0.0;  // along +x
  state.speed = 1.0;
  return state;
}

TEST(MaskRobotReturns, RemovesOtherBodiesAndKeepsTheRest) {
  const vehicle::VehicleOptions vehicle;  // 0.22 x 0.19 m, rear axle 0.035 m from the back
  const TimeNs t = 5'000'000'000;
  std::vector<Eigen::Vector2d> points = {{0.1, 0.0},   // inside robot 2 (body x in [-0.035, 0.185])
                                         {0.1, 0.12},  // 0.025 m beside it: within the margin
                                         {0.1, 0.2},   // 0.105 m beside it: kept
                                         {2.1, 0.0},   // inside robot 1, the ego: kept
                                         {5.0, 5.0}};  // nothing there: kept
  const std::vector<RobotState> robots = {moving_robot(1, {2.0, 0.0}, t),
                                          moving_robot(2, {0.0, 0.0}, t)};
  mask_robot_returns(points, robots, 1, vehicle, t);
  EXPECT_EQ(points, (std::vector<Eigen::Vector2d>{{0.1, 0.2}, {2.1, 0.0}, {5.0, 5.0}}));
}

TEST(MaskRobotReturns, PredictsAnOlderStateToTheScan) {
  // Robot 2's state is 100 ms older than the scan: at 1 m/s its body is 0.1 m further on.
  const vehicle::VehicleOptions vehicle;
  const TimeNs t = 5'000'000'000;
  const TimeNs older = t - 100'000'000;
  const std::vector<RobotState> robots = {moving_robot(2, {0.0, 0.0}, older)};
  std::vector<Eigen::Vector2d> points = {{0.27, 0.0}, {-0.09, 0.0}};
  mask_robot_returns(points, robots, 1, vehicle, t);
  // The front at 0.285 covers 0.27; the back at 0.065 no longer covers -0.09 (0.155 away).
  EXPECT_EQ(points, (std::vector<Eigen::Vector2d>{{-0.09, 0.0}}));
  // The prediction is bounded: a state 10 s old moves by kMaskPredictionLimit at most.
  points = {{0.1 + kMaskPredictionLimit, 0.0}, {3.0, 0.0}};
  mask_robot_returns(points,
                     std::vector<RobotState>{moving_robot(2, {0.0, 0.0}, t - 10'000'000'000)}, 1,
                     vehicle, t);
  EXPECT_EQ(points, (std::vector<Eigen::Vector2d>{{3.0, 0.0}}));
}

// A fresh plan is kept; a stale one (its agent killed) and a missing one (its agent not up)
// are planned round where the robot's state says it is, braking to rest there.
TEST(StandInForStalePlans, RobotsWithoutAFreshPlanStandWhereTheirStateIs) {
  const TimeNs now = 10'000'000'000;
  const auto plan = [](RobotId id, TimeNs stamp) {
    PlannedTrajectory t;
    t.robot_id = id;
    t.stamp = stamp;
    t.start_time = stamp;
    QuinticPiece piece;
    piece.duration = 4.0;
    piece.coefficients.col(0) = Eigen::Vector2d(9.0, 9.0);
    piece.coefficients.col(1) = Eigen::Vector2d(1.0, 0.0);
    t.pieces = {piece};
    return t;
  };
  std::vector<PlannedTrajectory> others = {plan(2, now - from_seconds(0.1)),
                                           plan(3, now - from_seconds(2.0))};
  RobotState standing = moving_robot(3, {1.0, 2.0}, now - from_seconds(0.05));
  standing.speed = 0.0;
  const std::vector<RobotState> states = {moving_robot(1, {0.0, 0.0}, now),
                                          moving_robot(2, {5.0, 0.0}, now), standing,
                                          moving_robot(4, {3.0, 0.0}, now)};
  stand_in_for_stale_plans(others, states, 1, now);
  ASSERT_EQ(others.size(), 3u);  // 2 kept, 3 replaced, 4 added; the ego never
  EXPECT_EQ(others[0], plan(2, now - from_seconds(0.1)));
  EXPECT_EQ(others[1].robot_id, 3u);
  EXPECT_LT((others[1].position_at(now + from_seconds(1.0)) - Eigen::Vector2d(1.0, 2.0)).norm(),
            1e-9);
  EXPECT_EQ(others[2].robot_id, 4u);
  // Robot 4 drives at 1 m/s along x: it brakes to rest (2 m/s^2: 0.47 m on) and stands there.
  const Eigen::Vector2d rest = others[2].position_at(now + from_seconds(1.4));
  EXPECT_NEAR(rest.x(), 3.0 + 0.5 * 1.875 * 1.0 / 2.0, 1e-6);
  EXPECT_LT((others[2].position_at(now + from_seconds(1.5)) - rest).norm(), 1e-9);
  EXPECT_GE(to_seconds(others[2].end_time() - now), 1.5);
}

}  // namespace
}  // namespace react::agent
