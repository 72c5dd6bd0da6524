// GridFreeSpace: its radii are true bounds (against a brute-force search), and the LiDAR's grid
// traversal and the ground-truth clearance give the same answers with it as without.

#include "react/sim/free_space.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

#include "react/sim/lidar.hpp"
#include "react/sim/map.hpp"
#include "react/sim/metrics.hpp"
#include "react/vehicle/footprint.hpp"

namespace react::sim {
namespace {

constexpr double kPi = std::numbers::pi;

// W x H cells of `resolution` with a rotated, shifted origin; about `fill` of them occupied,
// some unknown (255: never an obstacle) and some at 60 (an obstacle at threshold 50 only).
OccupancyGrid random_grid(std::uint32_t width, std::uint32_t height, double resolution, double fill,
                          std::uint64_t seed) {
  OccupancyGrid grid;
  grid.resolution = resolution;
  grid.origin.position = Eigen::Vector2d(-1.3, 0.7);
  grid.origin.heading = 0.4;
  grid.width = width;
  grid.height = height;
  grid.cells.assign(std::size_t{width} * height, 0);
  std::mt19937_64 random(seed);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  for (auto& cell : grid.cells) {
    const double u = uniform(random);
    if (u < fill) {
      cell = OccupancyGrid::kOccupied;
    } else if (u < 1.3 * fill) {
      cell = OccupancyGrid::kUnknown;
    } else if (u < 1.6 * fill) {
      cell = 60;
    }
  }
  return grid;
}

// Distance between the squares of cells a and b [cells].
double cell_distance(std::int64_t ax, std::int64_t ay, std::int64_t bx, std::int64_t by) {
  const double dx = std::max<double>(0.0, static_cast<double>(std::abs(ax - bx)) - 1.0);
  const double dy = std::max<double>(0.0, static_cast<double>(std::abs(ay - by)) - 1.0);
  return std::hypot(dx, dy);
}

TEST(GridFreeSpace, RadiiAreTrueAndNearlyTightBounds) {
  for (const std::uint8_t threshold : {std::uint8_t{OccupancyGrid::kOccupied}, std::uint8_t{50}}) {
    const OccupancyGrid grid = random_grid(47, 31, 0.05, 0.02, threshold);
    const GridFreeSpace free_space(grid, threshold);
    ASSERT_TRUE(free_space.matches(grid, threshold));
    EXPECT_FALSE(free_space.matches(grid, threshold - 1));
    for (std::uint32_t y = 0; y < grid.height; ++y) {
      for (std::uint32_t x = 0; x < grid.width; ++x) {
        double nearest = std::numeric_limits<double>::infinity();  // [cells]
        for (std::uint32_t oy = 0; oy < grid.height; ++oy) {
          for (std::uint32_t ox = 0; ox < grid.width; ++ox) {
            if (is_occupied(cell_at(grid, ox, oy), threshold)) {
              nearest = std::min(nearest, cell_distance(x, y, ox, oy));
            }
          }
        }
        const double r = free_space.radius(x, y);
        ASSERT_LE(r, nearest * grid.resolution) << "cell " << x << ", " << y;
        // d - 2 h against the squares' distance, which is at least d - 2 h (h = half diagonal)
        // and at most d: never more than 2 h = 1.42 cells below it.
        ASSERT_GE(r, (nearest - std::sqrt(2.0) - 0.01) * grid.resolution) << x << ", " << y;
      }
    }
  }
  OccupancyGrid free_grid = random_grid(8, 5, 0.1, 0.0, 1);
  const GridFreeSpace open(free_grid, OccupancyGrid::kOccupied);
  EXPECT_EQ(open.radius(3, 2), std::numeric_limits<double>::infinity());
}

TEST(GridFreeSpace, TheLidarTraversalHitsTheSameCells) {
  const OccupancyGrid grid = random_grid(160, 90, 0.05, 0.008, 7);
  const GridFreeSpace free_space(grid, OccupancyGrid::kOccupied);
  std::mt19937_64 random(11);
  std::uniform_real_distribution<double> x(-3.0, 8.0), y(-1.0, 7.0), angle(-kPi, kPi);
  int hits = 0;
  for (int i = 0; i < 20000; ++i) {
    const Eigen::Vector2d origin(x(random), y(random));
    const Eigen::Vector2d direction(std::cos(angle(random)), std::sin(angle(random)));
    // Axis-parallel rays too, where the traversal steps along one axis only.
    const Eigen::Vector2d ray = i % 10 == 0 ? Eigen::Vector2d(1.0, 0.0) : direction.normalized();
    const auto plain = cast_grid(grid, origin, ray, 8.0);
    const auto jumping = cast_grid(grid, origin, ray, 8.0, OccupancyGrid::kOccupied, &free_space);
    ASSERT_EQ(plain.has_value(), jumping.has_value()) << "ray " << i;
    if (plain) {
      ++hits;
      ASSERT_NEAR(*plain, *jumping, 1e-9) << "ray " << i;
    }
  }
  EXPECT_GT(hits, 4000);  // the comparison covered hits, not only misses
  // Built for another threshold, it is not used (the answer is the plain one).
  const GridFreeSpace other(grid, 50);
  const Eigen::Vector2d origin = grid_to_world(grid, Eigen::Vector2d(80.5, 45.5));
  for (int k = 0; k < 36; ++k) {
    const Eigen::Vector2d ray(std::cos(k * kPi / 18), std::sin(k * kPi / 18));
    EXPECT_EQ(cast_grid(grid, origin, ray, 8.0, OccupancyGrid::kOccupied, &other),
              cast_grid(grid, origin, ray, 8.0));
  }
}

TEST(GridFreeSpace, TheGroundTruthClearanceIsTheBruteForceOne) {
  const OccupancyGrid grid = random_grid(120, 80, 0.05, 0.003, 5);
  MetricsOptions options;
  options.clearance_search_radius = 0.8;
  std::mt19937_64 random(3);
  std::uniform_real_distribution<double> x(-2.0, 6.0), y(0.0, 5.5), angle(-kPi, kPi);
  vehicle::OrientedBox cell;
  cell.heading = grid.origin.heading;
  cell.half_length = cell.half_width = grid.resolution / 2.0;
  int capped = 0, found = 0;
  for (int i = 0; i < 400; ++i) {
    RobotState state;
    state.robot_id = 1;
    state.pose.position = Eigen::Vector2d(x(random), y(random));
    state.pose.heading = angle(random);
    const vehicle::OrientedBox body = vehicle::footprint_at(state.pose, options.vehicle);
    double expected = options.clearance_search_radius;
    for (std::uint32_t cy = 0; cy < grid.height; ++cy) {
      for (std::uint32_t cx = 0; cx < grid.width; ++cx) {
        if (!is_occupied(cell_at(grid, cx, cy), options.occupied_threshold)) continue;
        cell.center = cell_center(grid, cx, cy);
        expected = std::min(expected, vehicle::signed_distance(body, cell));
      }
    }
    GroundTruthMetrics metrics(options, &grid);
    const std::vector<RobotState> robots{state};
    metrics.add_step(0, robots, TrackedObstacles{});
    ASSERT_NEAR(metrics.summary().min_obstacle_clearance, expected, 1e-12) << "pose " << i;
    (expected < options.clearance_search_radius ? found : capped) += 1;
  }
  EXPECT_GT(capped, 20);
  EXPECT_GT(found, 100);
}

}  // namespace
}  // namespace react::sim
