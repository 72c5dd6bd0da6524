#include "react/sim/metrics.hpp"

#include <gtest/gtest.h>

#include <numbers>
#include <vector>

#include "react/sim/map.hpp"

namespace react::sim {
namespace {

constexpr double kPi = std::numbers::pi;

RobotState robot(RobotId id, double x, double y, double heading = 0.0) {
  RobotState state;
  state.robot_id = id;
  state.pose.position = Eigen::Vector2d(x, y);
  state.pose.heading = heading;
  return state;
}

// Robot 1 drives along y = 0 to +x, robot 2 along y = lateral to -x; they pass at step 20.
MetricsSummary passing(double lateral) {
  GroundTruthMetrics metrics(MetricsOptions{}, nullptr);
  for (int k = 0; k <= 40; ++k) {
    const std::vector<RobotState> robots{robot(1, 0.1 * k, 0.0),
                                         robot(2, 4.0 - 0.1 * k, lateral, kPi)};
    metrics.add_step(k * 100'000'000LL, robots, TrackedObstacles{});
  }
  return metrics.summary();
}

TEST(MetricsTest, TwoRobotsPassingAtAKnownDistance) {
  const MetricsSummary summary = passing(0.5);
  EXPECT_EQ(summary.steps, 41U);
  EXPECT_NEAR(summary.min_robot_distance, 0.5, 1e-12);
  EXPECT_EQ(summary.min_robot_distance_stamp, 2'000'000'000LL);
  // The bodies are 0.19 m wide: 0.5 - 0.19 between their long sides.
  EXPECT_NEAR(summary.min_robot_gap, 0.31, 1e-12);
  EXPECT_EQ(summary.collisions, 0);
  EXPECT_EQ(summary.min_obstacle_clearance, MetricsSummary::kNone);  // nothing to hit
  EXPECT_EQ(summary.formation_steps, 0U);
}

TEST(MetricsTest, OverlappingRobotsAreOneCollision) {
  // 0.15 m apart: the bodies overlap by 0.04 m over several consecutive steps, one event.
  const MetricsSummary summary = passing(0.15);
  EXPECT_NEAR(summary.min_robot_gap, -0.04, 1e-12);
  EXPECT_EQ(summary.collisions, 1);
  EXPECT_EQ(summary.robot_collisions, 1);
  EXPECT_EQ(summary.obstacle_collisions, 0);
  // The event: when they first touch (the bodies are 0.22 m long: step 19, 0.2 m apart along
  // x), the pair by id and their midpoint.
  ASSERT_EQ(summary.collision_events.size(), 1U);
  const CollisionEvent& event = summary.collision_events[0];
  EXPECT_EQ(event.stamp, 1'900'000'000LL);
  EXPECT_EQ(event.robot, 1U);
  EXPECT_EQ(event.with, CollisionEvent::With::kRobot);
  EXPECT_EQ(event.other, 2U);
  EXPECT_NEAR(event.position.x(), 2.0, 1e-12);
  EXPECT_NEAR(event.position.y(), 0.075, 1e-12);
  EXPECT_EQ(describe(event), "robot 1 and robot 2");
}

TEST(MetricsTest, ObstacleClearanceAndContacts) {
  // A 2 m x 2 m grid at 0.1 m with a wall column x in [1.5, 1.6].
  auto grid = make_free_grid(Eigen::Vector2d(0.0, 0.0), Eigen::Vector2d(2.0, 2.0), 0.1).value();
  for (std::uint32_t iy = 0; iy < grid.height; ++iy) {
    grid.cells[15 + iy * grid.width] = OccupancyGrid::kOccupied;
  }
  config::CircleObstacle post;
  post.center = Eigen::Vector2d(0.5, 1.0);
  post.radius = 0.1;
  GroundTruthMetrics metrics(MetricsOptions{}, &grid, {post});

  TrackedObstacles obstacles;
  TrackedObstacle disc;
  disc.id = 4;
  disc.position = Eigen::Vector2d(1.0, 0.3);
  disc.radius = 0.1;
  obstacles.obstacles = {disc};

  // Body at x in [0.965, 1.185], y in [0.905, 1.095]: 0.315 from the wall, 0.365 from the
  // post, 0.505 from the disc.
  const std::vector<RobotState> at_start{robot(1, 1.0, 1.0)};
  metrics.add_step(0, at_start, obstacles);
  EXPECT_NEAR(metrics.summary().min_obstacle_clearance, 0.315, 1e-9);
  EXPECT_EQ(metrics.summary().collisions, 0);

  // Into the wall by 0.085 m, and the disc moved onto the body.
  disc.position = Eigen::Vector2d(1.45, 0.9);
  obstacles.obstacles = {disc};
  const std::vector<RobotState> in_wall{robot(1, 1.4, 1.0)};
  metrics.add_step(1, in_wall, obstacles);
  // Body x in [1.365, 1.585]: 0.085 into the wall; the disc's centre is 0.005 below the body,
  // so it overlaps by 0.1 - 0.005 = 0.095, the deeper of the two.
  EXPECT_NEAR(metrics.summary().min_obstacle_clearance, -0.095, 1e-9);
  EXPECT_EQ(metrics.summary().min_obstacle_clearance_stamp, 1);
  EXPECT_EQ(metrics.summary().collisions, 2);  // the wall and the disc
  EXPECT_EQ(metrics.summary().obstacle_collisions, 2);
  ASSERT_EQ(metrics.summary().collision_events.size(), 2U);
  EXPECT_EQ(describe(metrics.summary().collision_events[0]), "robot 1 and the map");
  EXPECT_EQ(describe(metrics.summary().collision_events[1]), "robot 1 and dynamic obstacle 4");
  EXPECT_EQ(metrics.summary().collision_events[1].stamp, 1);
  metrics.add_step(2, in_wall, obstacles);  // still touching: no new event
  EXPECT_EQ(metrics.summary().collisions, 2);

  // The wall alone: 0.085 m of overlap with the cells of column 15.
  GroundTruthMetrics wall_only(MetricsOptions{}, &grid);
  wall_only.add_step(0, in_wall, TrackedObstacles{});
  EXPECT_NEAR(wall_only.summary().min_obstacle_clearance, -0.085, 1e-9);
  EXPECT_EQ(wall_only.summary().collisions, 1);

  // Backing onto the post: a third contact.
  const std::vector<RobotState> on_post{robot(1, 0.6, 1.0)};
  metrics.add_step(3, on_post, TrackedObstacles{});
  EXPECT_EQ(metrics.summary().collisions, 3);
  ASSERT_EQ(metrics.summary().collision_events.size(), 3U);
  EXPECT_EQ(describe(metrics.summary().collision_events[2]), "robot 1 and static obstacle 0");
}

TEST(MetricsTest, ClearanceIsCappedAtTheSearchRadius) {
  auto grid = make_free_grid(Eigen::Vector2d(0.0, 0.0), Eigen::Vector2d(10.0, 10.0), 0.1).value();
  grid.cells[0] = OccupancyGrid::kOccupied;  // far corner
  MetricsOptions options;
  options.clearance_search_radius = 1.0;
  GroundTruthMetrics metrics(options, &grid);
  const std::vector<RobotState> robots{robot(1, 5.0, 5.0)};
  metrics.add_step(0, robots, TrackedObstacles{});
  EXPECT_DOUBLE_EQ(metrics.summary().min_obstacle_clearance, 1.0);
}

TEST(MetricsTest, FormationErrorMaxAndMean) {
  GroundTruthMetrics metrics(MetricsOptions{}, nullptr);
  Eigen::Matrix2Xd offsets(2, 3);
  offsets << 0.3, -0.3, -0.3,  //
      0.0, 0.3, -0.3;
  ASSERT_TRUE(metrics.set_desired_formation({3, 1, 2}, offsets).ok());
  EXPECT_FALSE(metrics.set_desired_formation({3, 1}, offsets).ok());  // sizes differ

  // Step 0: the desired shape translated (error 0), robots listed in another order.
  const std::vector<RobotState> exact{robot(1, 4.7, 2.3), robot(2, 4.7, 1.7), robot(3, 5.3, 2.0)};
  metrics.add_step(0, exact, TrackedObstacles{});
  EXPECT_NEAR(metrics.summary().max_formation_error, 0.0, 1e-12);

  // Step 1: robot 3 lags behind.
  const std::vector<RobotState> lagging{robot(1, 4.7, 2.3), robot(2, 4.7, 1.7), robot(3, 4.9, 2.0)};
  metrics.add_step(1, lagging, TrackedObstacles{});
  Eigen::Matrix2Xd lagging_positions(2, 3);
  lagging_positions << 4.9, 4.7, 4.7,  //
      2.0, 2.3, 1.7;
  const double expected = formation::FormationError(offsets).value(lagging_positions);
  ASSERT_GT(expected, 0.0);
  EXPECT_NEAR(metrics.summary().max_formation_error, expected, 1e-12);
  EXPECT_NEAR(metrics.summary().mean_formation_error, expected / 2.0, 1e-12);

  // A step missing one of the formation's robots is not evaluated.
  const std::vector<RobotState> partial{robot(1, 4.7, 2.3)};
  metrics.add_step(2, partial, TrackedObstacles{});
  EXPECT_EQ(metrics.summary().formation_steps, 2U);
  EXPECT_EQ(metrics.summary().steps, 3U);
}

}  // namespace
}  // namespace react::sim
