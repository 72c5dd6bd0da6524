#include "react/assignment/grid_problem.hpp"

#include <gtest/gtest.h>

#include <limits>

namespace react::assignment {
namespace {

TEST(GridGraph, LinearIndexingAndItsInverse) {
  const GridGraph grid(5, 3);
  EXPECT_EQ(grid.vertex_count(), 15);
  for (int y = 0; y < 3; ++y) {
    for (int x = 0; x < 5; ++x) {
      const int index = grid.index({x, y});
      EXPECT_EQ(index, x + y * (4 + 1));  // index = x + y (max(x) + 1)
      EXPECT_EQ(grid.point(index), (GridPoint{x, y}));
    }
  }
  EXPECT_TRUE(GridGraph::adjacent({1, 1}, {1, 2}));
  EXPECT_FALSE(GridGraph::adjacent({1, 1}, {2, 2}));
  EXPECT_FALSE(GridGraph::adjacent({1, 1}, {1, 1}));
}

TEST(MakeGridProblem, AlignsTargetsLongitudinallyAndRounds) {
  // Two robots at x = 10 and targets far ahead at x = 30: after alignment both start at x = 10.
  GridOptions options;
  options.cell_x = 0.5;
  options.cell_y = 1.0;
  const Result<GridInstance> instance =
      make_grid_problem({{10.0, 0.0}, {10.0, 1.0}}, {{30.0, 0.0}, {30.5, 1.0}}, options);
  ASSERT_TRUE(instance.ok()) << instance.error().message;
  const GridProblem& p = instance->problem;
  EXPECT_EQ(p.robots, (std::vector<GridPoint>{{0, 0}, {0, 1}}));
  EXPECT_EQ(p.targets, (std::vector<GridPoint>{{0, 0}, {1, 1}}));
  EXPECT_EQ(p.grid.width(), 2);
  EXPECT_EQ(p.grid.height(), 2);
  EXPECT_EQ(p.dx_max, 1);
  EXPECT_DOUBLE_EQ(instance->frame.target_shift_x, -20.0);
  EXPECT_TRUE(instance->frame.to_metric({1, 1}).isApprox(Eigen::Vector2d(10.5, 1.0)));
}

TEST(MakeGridProblem, RefusesBadInputWithAReason) {
  const GridOptions options;
  EXPECT_EQ(make_grid_problem({}, {}, options).error().message, "no robots");
  EXPECT_EQ(make_grid_problem({{0, 0}}, {}, options).error().message, "1 robots but 0 targets");
  EXPECT_EQ(make_grid_problem({{std::numeric_limits<double>::quiet_NaN(), 0}}, {{0, 0}}, options)
                .error()
                .message,
            "robot 0 is not finite");
  EXPECT_EQ(make_grid_problem({{0, 0}, {0.1, 0}}, {{0, 0}, {3, 0}}, options).error().message,
            "robot 1 shares cell (0, 0) with another robot after rounding");
  EXPECT_EQ(make_grid_problem({{0, 0}, {3, 0}}, {{5, 1}, {5.2, 1}}, options).error().message,
            "target 1 shares cell (0, 1) with another target after rounding");
  GridOptions bad = options;
  bad.cell_x = 0.0;
  EXPECT_FALSE(make_grid_problem({{0, 0}}, {{1, 1}}, bad).ok());
  EXPECT_FALSE(make_grid_problem({{0, 0}}, {{1, 1e12}}, options).ok());  // 10^12 cells wide
}

TEST(CostModel, LateralMovesCostDxMax) {
  GridProblem p;
  p.grid = GridGraph(10, 3);
  p.dx_max = 9;
  EXPECT_EQ(move_cost(p, {2, 1}, {2, 1}), 0);
  EXPECT_EQ(move_cost(p, {2, 1}, {3, 1}), 1);
  EXPECT_EQ(move_cost(p, {2, 1}, {2, 2}), 9);
  EXPECT_EQ(free_path_cost(p, {0, 0}, {4, 2}), 4 + 2 * 9);
}

}  // namespace
}  // namespace react::assignment
