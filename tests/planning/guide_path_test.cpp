// GuidePathSearch (guide_path.hpp): the grid path round obstacle points grown by a clearance
// radius, string-pulled, that seeds RobotPlanner when the straight line to the goal is blocked.
// Heap allocations are counted by react_allocation_counter (tests/support).
#include "react/planning/guide_path.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "allocation_counter.hpp"

namespace react::planning {
namespace {

using Points = std::vector<Eigen::Vector2d>;

// Points every `step` from `a` to `b` (both included).
Points wall(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double step = 0.05) {
  const int n = static_cast<int>(std::ceil((b - a).norm() / step));
  Points out;
  for (int k = 0; k <= n; ++k) out.push_back(a + (b - a) * (static_cast<double>(k) / n));
  return out;
}

// The smallest distance from the polyline to the points, sampled every millimetre.
double sampled_clearance(const Points& path, const Points& points) {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t s = 1; s < path.size(); ++s) {
    const Eigen::Vector2d a = path[s - 1];
    const Eigen::Vector2d b = path[s];
    const int n = std::max(1, static_cast<int>(std::ceil((b - a).norm() / 0.001)));
    for (int k = 0; k <= n; ++k) {
      const Eigen::Vector2d p = a + (b - a) * (static_cast<double>(k) / n);
      for (const Eigen::Vector2d& q : points) best = std::min(best, (p - q).norm());
    }
  }
  return best;
}

double length(const Points& path) {
  double sum = 0.0;
  for (std::size_t k = 1; k < path.size(); ++k) sum += (path[k] - path[k - 1]).norm();
  return sum;
}

// ------------------------------------------------------------------------------------ Options

TEST(GuidePathSearch, RejectsBadOptions) {
  const auto with = [](auto change) {
    GuidePathOptions options;
    change(options);
    return options;
  };
  EXPECT_NO_THROW(GuidePathSearch{});
  EXPECT_THROW(GuidePathSearch(with([](GuidePathOptions& o) { o.cell = 0.0; })),
               std::invalid_argument);
  EXPECT_THROW(GuidePathSearch(with(
                   [](GuidePathOptions& o) { o.cell = std::numeric_limits<double>::quiet_NaN(); })),
               std::invalid_argument);
  EXPECT_THROW(GuidePathSearch(with([](GuidePathOptions& o) { o.margin = -0.1; })),
               std::invalid_argument);
  EXPECT_THROW(GuidePathSearch(with([](GuidePathOptions& o) {
                 o.clearance = std::numeric_limits<double>::infinity();
               })),
               std::invalid_argument);
  EXPECT_THROW(GuidePathSearch(with([](GuidePathOptions& o) { o.max_cells_per_side = 1; })),
               std::invalid_argument);
}

// ------------------------------------------------------------------------ segment_near_points

TEST(SegmentNearPoints, MeasuresToTheSegmentNotTheLine) {
  const Eigen::Vector2d a(0.0, 0.0);
  const Eigen::Vector2d b(2.0, 0.0);
  EXPECT_TRUE(segment_near_points(a, b, Points{{1.0, 0.29}}, 0.3));
  EXPECT_FALSE(segment_near_points(a, b, Points{{1.0, 0.31}}, 0.3));
  EXPECT_FALSE(segment_near_points(a, b, Points{{1.0, 0.3}}, 0.3));  // closer than, not at
  // Beyond the ends: the distance to the end point.
  EXPECT_FALSE(segment_near_points(a, b, Points{{2.25, 0.2}}, 0.3));
  EXPECT_TRUE(segment_near_points(a, b, Points{{2.2, 0.1}}, 0.3));
  // A degenerate segment is a point; non-finite points are ignored; no points, nothing near.
  EXPECT_TRUE(segment_near_points(a, a, Points{{0.1, 0.1}}, 0.3));
  EXPECT_FALSE(segment_near_points(
      a, b, Points{{std::nan(""), 0.0}, {1.0, std::numeric_limits<double>::infinity()}}, 0.3));
  EXPECT_FALSE(segment_near_points(a, b, Points{}, 0.3));
}

// -------------------------------------------------------------------------- resample_polyline

TEST(ResamplePolyline, SpacesThePointsEvenlyInArcLength) {
  // An L of length 4: 3 along x, then 1 along y; M = 8 pieces, 7 interior points 0.5 apart.
  const Points path = {{0.0, 0.0}, {3.0, 0.0}, {3.0, 1.0}};
  Eigen::Matrix2Xd interior(2, 7);
  resample_polyline(path, interior);
  for (int k = 1; k <= 7; ++k) {
    const double s = 0.5 * k;
    const Eigen::Vector2d expected =
        s <= 3.0 ? Eigen::Vector2d(s, 0.0) : Eigen::Vector2d(3.0, s - 3.0);
    EXPECT_LT((interior.col(k - 1) - expected).norm(), 1e-12) << "k " << k;
  }
}

TEST(ResamplePolyline, SkipsRepeatedVerticesAndHoldsASinglePoint) {
  const Points repeated = {{0.0, 0.0}, {0.0, 0.0}, {2.0, 0.0}, {2.0, 0.0}};
  Eigen::Matrix2Xd interior(2, 3);
  resample_polyline(repeated, interior);
  for (int k = 1; k <= 3; ++k) {
    EXPECT_LT((interior.col(k - 1) - Eigen::Vector2d(0.5 * k, 0.0)).norm(), 1e-12) << "k " << k;
  }
  resample_polyline(Points{{1.0, 2.0}}, interior);
  for (int k = 0; k < 3; ++k) EXPECT_EQ(interior.col(k), Eigen::Vector2d(1.0, 2.0));
}

// ----------------------------------------------------------------------------------- Search

TEST(GuidePathSearch, IsFalseWhenTheStraightLineIsFree) {
  GuidePathSearch search;
  Points path = {{9.0, 9.0}};  // cleared
  // Points beside the line, all farther than the clearance (0.3 m) from it.
  const Points points = {{1.0, 0.5}, {2.0, -0.4}, {3.0, 0.31}};
  EXPECT_FALSE(search.search({0.0, 0.0}, {4.0, 0.0}, points, path));
  EXPECT_TRUE(path.empty());
  EXPECT_FALSE(search.search({0.0, 0.0}, {4.0, 0.0}, Points{}, path));
  EXPECT_TRUE(path.empty());
}

TEST(GuidePathSearch, GoesRoundAWallAcrossTheChord) {
  GuidePathSearch search;  // cell 0.1, margin 1, clearance 0.3
  const Eigen::Vector2d from(0.0, 0.0);
  const Eigen::Vector2d to(4.0, 0.0);
  const Points points = wall({2.0, -0.5}, {2.0, 0.5});
  Points path;
  ASSERT_TRUE(search.search(from, to, points, path));
  ASSERT_GE(path.size(), 3u);
  EXPECT_EQ(path.front(), from);
  EXPECT_EQ(path.back(), to);
  // Round one end of the wall, longer than the chord by more than half a cell.
  EXPECT_GT(length(path), (to - from).norm() + 0.05);
  double farthest = 0.0;
  for (const Eigen::Vector2d& p : path) farthest = std::max(farthest, std::abs(p.y()));
  EXPECT_GT(farthest, 0.5);
  // Each segment keeps the clearance from every point (here, along the grid's axes, the path
  // runs past the wall's end at the clearance itself: (1.8, -0.8) to (2.3, -0.8)).
  const double clearance = sampled_clearance(path, points);
  EXPECT_GE(clearance, search.options().clearance) << clearance;
}

TEST(GuidePathSearch, KeepsTheClearanceUpToTheGridRoundATiltedWall) {
  // Off the grid's axes the segments are checked every half cell against the cell each check
  // point falls in (free: its centre at least the clearance from every point), so they keep the
  // clearance up to cell * (sqrt(2) / 2 + 1 / 4).
  GuidePathSearch search;
  const GuidePathOptions& o = search.options();
  const double bound = o.clearance - o.cell * (std::numbers::sqrt2 / 2.0 + 0.25);
  for (int t = 0; t < 12; ++t) {
    const double angle = 0.9 + 0.12 * t;  // across the chord
    const Eigen::Vector2d centre(2.0 + 0.037 * t, 0.05 * (t % 5) - 0.1);
    const Eigen::Vector2d along(std::cos(angle), std::sin(angle));
    const Points points = wall(centre - 0.5 * along, centre + 0.5 * along);
    Points path;
    ASSERT_TRUE(search.search({0.0, 0.0}, {4.0, 0.3}, points, path)) << "angle " << angle;
    EXPECT_EQ(path.front(), Eigen::Vector2d(0.0, 0.0));
    EXPECT_EQ(path.back(), Eigen::Vector2d(4.0, 0.3));
    EXPECT_GE(sampled_clearance(path, points), bound) << "angle " << angle;
  }
}

TEST(GuidePathSearch, IsFalseWhenTheGoalIsEnclosed) {
  GuidePathSearch search;
  const Eigen::Vector2d to(3.0, 0.0);
  // A ring of radius 0.8 round the goal, points 0.05 apart: the goal's cell is free, no way in.
  Points ring;
  for (int k = 0; k < 100; ++k) {
    const double a = 2.0 * std::numbers::pi * k / 100.0;
    ring.push_back(to + 0.8 * Eigen::Vector2d(std::cos(a), std::sin(a)));
  }
  Points path;
  EXPECT_FALSE(search.search({0.0, 0.0}, to, ring, path));
  EXPECT_TRUE(path.empty());
  // With a gap at the top of the ring (a fifth of it) the way in is found.
  Points open_ring = ring;
  open_ring.erase(open_ring.begin() + 15, open_ring.begin() + 35);
  ASSERT_TRUE(search.search({0.0, 0.0}, to, open_ring, path));
  EXPECT_EQ(path.back(), to);
}

TEST(GuidePathSearch, IsFalseWhenTheBoxIsTooLarge) {
  // 20 m + 2 x 1 m margin at 0.1 m: 221 cells along x, more than max_cells_per_side 200.
  GuidePathOptions options;
  options.max_cells_per_side = 200;
  GuidePathSearch small(options);
  const Eigen::Vector2d from(0.0, 0.0);
  const Eigen::Vector2d to(20.0, 0.0);
  const Points points = wall({10.0, -0.5}, {10.0, 0.5});
  Points path;
  EXPECT_FALSE(small.search(from, to, points, path));
  EXPECT_TRUE(path.empty());
  // With the default 400 the same search finds the way round.
  GuidePathSearch large;
  EXPECT_TRUE(large.search(from, to, points, path));
  // And the default box ends at 400 cells: 40 m + 2 m margin is 421.
  EXPECT_FALSE(large.search(from, {40.0, 0.0}, wall({20.0, -0.5}, {20.0, 0.5}), path));
}

TEST(GuidePathSearch, IsFalseForAShallowDetour) {
  // One point 0.25 m beside the chord blocks it (clearance 0.3 m), but the way past it is barely
  // longer than the chord: the straight line serves as well.
  GuidePathSearch search;
  Points path;
  EXPECT_FALSE(search.search({0.0, 0.0}, {4.0, 0.0}, Points{{2.0, 0.25}}, path));
  EXPECT_TRUE(path.empty());
}

TEST(GuidePathSearch, IsDeterministic) {
  const Eigen::Vector2d from(0.0, 0.0);
  const Eigen::Vector2d to(4.0, 0.5);
  // Two walls, each closing the box (y in [-1, 1.5]) on one side: below the first, above the
  // second.
  Points points = wall({2.0, -0.2}, {2.0, 1.5});
  const Points more = wall({3.0, -1.0}, {3.0, 0.2});
  points.insert(points.end(), more.begin(), more.end());
  GuidePathSearch search;
  Points first;
  ASSERT_TRUE(search.search(from, to, points, first));
  // Again with the same object, after a different search in a different box (buffers reused),
  // and with a fresh object: the same path, exactly.
  Points other;
  ASSERT_TRUE(search.search({-1.0, -1.0}, {5.0, 1.0}, wall({1.0, -3.0}, {1.0, 1.0}), other));
  EXPECT_NE(other, first);
  Points again;
  ASSERT_TRUE(search.search(from, to, points, again));
  EXPECT_EQ(again, first);
  GuidePathSearch fresh;
  Points from_fresh;
  ASSERT_TRUE(fresh.search(from, to, points, from_fresh));
  EXPECT_EQ(from_fresh, first);
}

TEST(GuidePathSearch, DoesNotAllocateOnceItsBuffersHaveGrown) {
  const Points points = wall({2.0, -0.5}, {2.0, 0.5});
  GuidePathSearch search;
  Points path;
  ASSERT_TRUE(search.search({0.0, 0.0}, {4.0, 0.0}, points, path));
  const long before = test::heap_allocations();
  for (int k = 0; k < 3; ++k) {
    ASSERT_TRUE(search.search({0.0, 0.0}, {4.0, 0.0}, points, path));
  }
  EXPECT_EQ(test::heap_allocations(), before);
}

}  // namespace
}  // namespace react::planning
