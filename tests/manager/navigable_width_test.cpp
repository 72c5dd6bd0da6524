#include "react/manager/navigable_width.hpp"

#include <gtest/gtest.h>

#include "corridor.hpp"

namespace react::manager {
namespace {

constexpr double kCell = 0.05;  // map resolution: widths are exact to one cell

// 10 m x 4 m map, route along y = 2 from x = 0.5. The corridor is 2.4 m wide (y in [0.8, 3.2])
// except for x in [4, 6], where it narrows to 1.6 m off-centre (y in [1.3, 2.9]).
OccupancyGrid narrowing_grid() {
  return test::corridor_grid(10.0, 4.0, kCell,
                             {{0.0, 4.0, 0.8, 3.2}, {4.0, 6.0, 1.3, 2.9}, {6.0, 10.0, 0.8, 3.2}});
}

RouteReference route() { return RouteReference::create({{0.5, 2.0}, {9.5, 2.0}}, 0.5, 0).value(); }

// A disc of radius 0.2 entering the narrow part from the right wall, 0.5 m/s towards +y, at
// (5, 0.5) at t = 0.
TrackedObstacles entering_disc() {
  TrackedObstacles obstacles;
  obstacles.stamp = 0;
  TrackedObstacle o;
  o.id = 7;
  o.position = {5.0, 0.5};
  o.velocity = {0.0, 0.5};
  o.radius = 0.2;
  obstacles.obstacles.push_back(o);
  return obstacles;
}

TEST(NavigableWidth, ExactWidthsInANarrowingCorridor) {
  const OccupancyGrid grid = narrowing_grid();
  const NavigableWidth width(route());
  const WidthAt wide = width.at(1.5, 0, &grid, nullptr).value();  // x = 2
  EXPECT_NEAR(wide.width, 2.4, kCell);
  EXPECT_NEAR(wide.left, 1.2, kCell);
  EXPECT_NEAR(wide.right, 1.2, kCell);
  EXPECT_NEAR(wide.center_offset, 0.0, kCell);

  const WidthAt narrow = width.at(4.5, 0, &grid, nullptr).value();  // x = 5
  EXPECT_NEAR(narrow.width, 1.6, kCell);
  EXPECT_NEAR(narrow.left, 0.9, kCell);
  EXPECT_NEAR(narrow.right, 0.7, kCell);
  EXPECT_NEAR(narrow.center_offset, 0.1, kCell);

  // Without a map: only max_half_width bounds it.
  const WidthAt open = width.at(1.5, 0, nullptr, nullptr).value();
  EXPECT_NEAR(open.width, 5.0, 1e-9);
}

TEST(NavigableWidth, OutsideTheMapAndUnknownCellsAreOccupied) {
  OccupancyGrid grid = narrowing_grid();
  // Unknown strip in the wide part at y in [2.5, 2.6): the left extent ends there.
  for (std::uint32_t x = 0; x < 80; ++x) grid.cells[x + std::size_t{50} * grid.width] = 255;
  const NavigableWidth width(route());
  EXPECT_NEAR(width.at(1.5, 0, &grid, nullptr)->left, 0.5, kCell);
  NavigableWidthOptions lenient;
  lenient.unknown_is_occupied = false;
  EXPECT_NEAR(NavigableWidth(route(), lenient).at(1.5, 0, &grid, nullptr)->left, 1.2, kCell);
  // A route point beyond the map (s = 10 is x = 10.5): everything blocked.
  EXPECT_EQ(width.at(10.0, 0, &grid, nullptr)->width, 0.0);
}

TEST(NavigableWidth, MovingDiscEntersTheCorridor) {
  const OccupancyGrid grid = narrowing_grid();
  const TrackedObstacles disc = entering_disc();
  const NavigableWidth width(route());
  // t = 0: the disc is inside the wall.
  EXPECT_NEAR(width.at(4.5, 0, &grid, &disc)->width, 1.6, kCell);
  // t = 2 s: centre at y = 1.5, the right extent ends at its top, 1.7.
  const WidthAt half = width.at(4.5, from_seconds(2.0), &grid, &disc).value();
  EXPECT_NEAR(half.right, 0.3, kCell);
  EXPECT_NEAR(half.width, 1.2, kCell);
  // t = 3 s: on the route point; the wider side (left, y in [2.2, 2.9]) remains.
  const WidthAt blocked = width.at(4.5, from_seconds(3.0), &grid, &disc).value();
  EXPECT_NEAR(blocked.width, 0.7, kCell);
  EXPECT_NEAR(blocked.center_offset, 0.55, kCell);
  // Both free runs, right of the disc (y in [1.3, 1.8]) and left of it (the interval).
  ASSERT_EQ(blocked.free.size(), 2u);
  EXPECT_NEAR(blocked.free[0].lo, -0.7, kCell);
  EXPECT_NEAR(blocked.free[0].hi, -0.2, kCell);
  EXPECT_NEAR(blocked.free[1].lo, 0.2, kCell);
  EXPECT_NEAR(blocked.free[1].hi, 0.9, kCell);
  ASSERT_EQ(half.free.size(), 1u);  // one run, the interval
  EXPECT_NEAR(half.free.front().lo, -half.right, 1e-12);
  EXPECT_NEAR(half.free.front().hi, half.left, 1e-12);
  // A static disc does the same without moving.
  NavigableWidthOptions with_static;
  DiscObstacle post;
  post.center = {2.0, 1.5};
  post.radius = 0.2;
  with_static.static_obstacles.push_back(post);
  EXPECT_NEAR(NavigableWidth(route(), with_static).at(1.5, 0, &grid, nullptr)->right, 0.3, kCell);
}

TEST(NavigableWidth, ProfileAheadPredictsObstaclesToArrival) {
  const OccupancyGrid grid = narrowing_grid();
  const NavigableWidth width(route());
  ProfileRequest request;
  request.front = 1.5;  // x = 2
  request.from = -1.0;
  request.to = 3.0;
  request.step = 0.1;
  request.now = 0;
  request.speed = 1.0;
  const auto profile = width.profile(request, &grid, nullptr).value();
  ASSERT_EQ(profile.size(), 41u);
  EXPECT_NEAR(profile.front().s, -1.0, 1e-12);
  EXPECT_NEAR(profile.back().s, 3.0, 1e-12);
  for (const formation::WidthSample& sample : profile) {
    const double x = 2.0 + sample.s;
    if (x < 3.95) {
      EXPECT_NEAR(sample.width, 2.4, kCell) << "x = " << x;
    }
    if (x > 4.05) {
      EXPECT_NEAR(sample.width, 1.6, kCell) << "x = " << x;
    }
  }
  // The disc reaches the route point (y = 2 at x = 5) at t = 3 s, when the front gets to
  // relative s = 3 (x = 5) at 1 m/s.
  const TrackedObstacles disc = entering_disc();
  const auto moving = width.profile(request, &grid, &disc).value();
  EXPECT_NEAR(moving.back().width, 0.7, kCell);
  EXPECT_EQ(moving.back().free, (width.at(4.5, from_seconds(3.0), &grid, &disc)->free));
  // Bad requests are refused.
  request.step = 0.0;
  EXPECT_FALSE(width.profile(request, &grid, nullptr));
}

TEST(NavigableWidth, RefusesMalformedInput) {
  OccupancyGrid grid = narrowing_grid();
  grid.cells.pop_back();
  const NavigableWidth width(route());
  EXPECT_FALSE(width.at(1.0, 0, &grid, nullptr));
  TrackedObstacles bad = entering_disc();
  bad.obstacles[0].radius = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(width.at(1.0, 0, nullptr, &bad));
}

}  // namespace
}  // namespace react::manager
