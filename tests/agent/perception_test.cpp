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

}  // namespace
}  // namespace react::agent
