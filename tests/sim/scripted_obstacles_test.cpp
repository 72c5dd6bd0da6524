#include "react/sim/scripted_obstacles.hpp"

#include <gtest/gtest.h>

namespace react::sim {
namespace {

// An L-shaped path (0,0) -> (2,0) -> (2,1): 3 m, at 0.5 m/s, starting at 2 s.
config::DynamicObstacle l_path(bool loop) {
  config::DynamicObstacle obstacle;
  obstacle.id = 7;
  obstacle.radius = 0.2;
  obstacle.waypoints = {Eigen::Vector2d(0.0, 0.0), Eigen::Vector2d(2.0, 0.0),
                        Eigen::Vector2d(2.0, 1.0)};
  obstacle.speed = 0.5;
  obstacle.start_s = 2.0;
  obstacle.loop = loop;
  return obstacle;
}

void expect_state(const ObstacleState& state, Eigen::Vector2d position, Eigen::Vector2d velocity) {
  EXPECT_NEAR(state.position.x(), position.x(), 1e-12);
  EXPECT_NEAR(state.position.y(), position.y(), 1e-12);
  EXPECT_NEAR(state.velocity.x(), velocity.x(), 1e-12);
  EXPECT_NEAR(state.velocity.y(), velocity.y(), 1e-12);
}

TEST(ScriptedObstaclesTest, WaitsMovesAndStops) {
  const auto path = ScriptedPath::create(l_path(false));
  ASSERT_TRUE(path.ok()) << path.error().message;
  EXPECT_DOUBLE_EQ(path->length(), 3.0);
  const Eigen::Vector2d zero = Eigen::Vector2d::Zero();
  expect_state(path->state(-1.0), {0.0, 0.0}, zero);  // before the scenario start
  expect_state(path->state(0.0), {0.0, 0.0}, zero);   // waiting
  expect_state(path->state(1.999), {0.0, 0.0}, zero);
  expect_state(path->state(2.0), {0.0, 0.0}, {0.5, 0.0});  // sets off
  expect_state(path->state(3.0), {0.5, 0.0}, {0.5, 0.0});
  expect_state(path->state(6.0), {2.0, 0.0}, {0.0, 0.5});  // on the corner: the next segment
  expect_state(path->state(7.0), {2.0, 0.5}, {0.0, 0.5});
  expect_state(path->state(8.0), {2.0, 1.0}, zero);  // arrived (3 m / 0.5 m/s after 2 s)
  expect_state(path->state(100.0), {2.0, 1.0}, zero);
}

TEST(ScriptedObstaclesTest, LoopsThroughTheClosingSegment) {
  const auto path = ScriptedPath::create(l_path(true));
  ASSERT_TRUE(path.ok());
  // Closing segment (2,1) -> (0,0): sqrt(5) m; one lap 3 + sqrt(5).
  const double lap = 3.0 + std::sqrt(5.0);
  EXPECT_DOUBLE_EQ(path->length(), lap);
  const Eigen::Vector2d back = Eigen::Vector2d(-2.0, -1.0) / std::sqrt(5.0) * 0.5;
  // Halfway along the closing segment: 3 + sqrt(5) / 2 m after the start.
  expect_state(path->state(2.0 + (3.0 + std::sqrt(5.0) / 2.0) / 0.5), {1.0, 0.5}, back);
  // A lap and 1 m later: (1, 0) again, moving along +x.
  expect_state(path->state(2.0 + (lap + 1.0) / 0.5), {1.0, 0.0}, {0.5, 0.0});
}

TEST(ScriptedObstaclesTest, TrackedObstaclesAtAStamp) {
  config::DynamicObstacle other = l_path(false);
  other.id = 9;
  other.radius = 0.3;
  other.start_s = 0.0;
  other.waypoints = {Eigen::Vector2d(5.0, 5.0), Eigen::Vector2d(5.0, 1.0)};
  other.speed = 1.0;
  const TimeNs start = 1'000 * kNanosecondsPerSecond;
  const auto obstacles = ScriptedObstacles::create({l_path(false), other}, start);
  ASSERT_TRUE(obstacles.ok()) << obstacles.error().message;
  ASSERT_EQ(obstacles->size(), 2U);

  const TimeNs stamp = start + 3 * kNanosecondsPerSecond;
  const TrackedObstacles tracked = obstacles->at(stamp);
  EXPECT_EQ(tracked.stamp, stamp);
  ASSERT_EQ(tracked.obstacles.size(), 2U);
  EXPECT_EQ(tracked.obstacles[0].id, 7U);
  EXPECT_DOUBLE_EQ(tracked.obstacles[0].radius, 0.2);
  EXPECT_NEAR(tracked.obstacles[0].position.x(), 0.5, 1e-9);
  EXPECT_EQ(tracked.obstacles[1].id, 9U);
  EXPECT_NEAR(tracked.obstacles[1].position.y(), 2.0, 1e-9);
  EXPECT_NEAR(tracked.obstacles[1].velocity.y(), -1.0, 1e-12);
}

TEST(ScriptedObstaclesTest, RefusesBadInput) {
  auto bad = l_path(false);
  bad.speed = 0.0;
  EXPECT_FALSE(ScriptedPath::create(bad).ok());
  bad = l_path(false);
  bad.waypoints.resize(1);
  EXPECT_FALSE(ScriptedPath::create(bad).ok());
  bad = l_path(false);
  bad.waypoints = {Eigen::Vector2d(1.0, 1.0), Eigen::Vector2d(1.0, 1.0)};
  EXPECT_FALSE(ScriptedPath::create(bad).ok());
  const auto duplicate = ScriptedObstacles::create({l_path(false), l_path(true)});
  ASSERT_FALSE(duplicate.ok());
  EXPECT_NE(duplicate.error().message.find("duplicate"), std::string::npos);
}

}  // namespace
}  // namespace react::sim
