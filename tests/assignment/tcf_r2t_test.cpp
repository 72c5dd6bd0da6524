#include "react/assignment/tcf_r2t.hpp"

#include <gtest/gtest.h>

#include <random>
#include <set>

#include "exhaustive.hpp"
#include "lemon_reference.hpp"
#include "react/assignment/conflict_checker.hpp"
#include "react/assignment/hungarian_baseline.hpp"

namespace react::assignment {
namespace {

GridProblem make_problem(int width, int height, std::vector<GridPoint> robots,
                         std::vector<GridPoint> targets, std::int64_t dx_max = -1) {
  GridProblem p;
  p.grid = GridGraph(width, height);
  p.robots = std::move(robots);
  p.targets = std::move(targets);
  p.dx_max = dx_max > 0 ? dx_max : std::max(1, width - 1);
  return p;
}

TcfR2tResult solve_checked(const GridProblem& problem, TcfR2tOptions options = {}) {
  TcfR2tSolver solver(options);
  Result<TcfR2tResult> result = solver.solve(problem);
  EXPECT_TRUE(result.ok()) << result.error().message;
  if (!result.ok()) return {};
  const ConflictReport report = check_solution(problem, result->solution);
  EXPECT_TRUE(report.ok()) << report.problems.front();
  return result.value();
}

int waits(const std::vector<GridPoint>& path) {
  int count = 0;
  for (std::size_t t = 1; t < path.size(); ++t) count += path[t] == path[t - 1] ? 1 : 0;
  return count;
}

// In the manner of Fig. TCF-R2T: two robots R1, R2 in one row and targets G1, G2 ahead in the
// next column, longitudinally aligned first (the targets start 5 m ahead).
TEST(TcfR2t, TwoRobotExample) {
  GridOptions options;
  const Result<GridInstance> instance =
      make_grid_problem({{0.0, 0.0}, {1.0, 0.0}}, {{5.0, 1.0}, {6.0, 1.0}}, options);
  ASSERT_TRUE(instance.ok()) << instance.error().message;
  const GridProblem& p = instance->problem;
  EXPECT_EQ(p.targets, (std::vector<GridPoint>{{0, 1}, {1, 1}}));
  const TcfR2tResult r = solve_checked(p);
  // Each robot changes column once (Delta x_max = 1 on this 2-wide grid), straight across.
  EXPECT_EQ(r.solution.makespan, 1);
  EXPECT_EQ(r.solution.assignment, (std::vector<int>{0, 1}));
  EXPECT_EQ(r.solution.column_changes, 2);
  EXPECT_EQ(r.solution.cost, 2 * p.dx_max);
}

TEST(TcfR2t, RobotsOnTheirTargetsStay) {
  const GridProblem p = make_problem(3, 2, {{0, 0}, {2, 1}}, {{2, 1}, {0, 0}});
  const TcfR2tResult r = solve_checked(p);
  EXPECT_EQ(r.solution.makespan, 0);
  EXPECT_EQ(r.solution.cost, 0);
  EXPECT_EQ(r.solution.assignment, (std::vector<int>{1, 0}));
}

TEST(TcfR2t, PrefersLongitudinalMovesToColumnChanges) {
  // Robot 0 could take target 1 (one lateral move, cost Delta x_max = 9) or target 0 (three
  // longitudinal moves): the cost model makes the column change the expensive choice.
  const GridProblem p = make_problem(10, 2, {{0, 0}, {3, 1}}, {{3, 0}, {6, 1}}, 9);
  const TcfR2tResult r = solve_checked(p);
  EXPECT_EQ(r.solution.assignment, (std::vector<int>{0, 1}));
  EXPECT_EQ(r.solution.column_changes, 0);
  EXPECT_EQ(r.solution.cost, 6);
  EXPECT_EQ(r.solution.makespan, 3);
}

TEST(TcfR2t, FollowingInATrainNeedsNoGap) {
  // One lane: both robots move forward together; the rear one enters the cell the front one
  // leaves in the same step (no vertex or swap conflict).
  const GridProblem p = make_problem(4, 1, {{0, 0}, {1, 0}}, {{2, 0}, {3, 0}});
  const TcfR2tResult r = solve_checked(p);
  EXPECT_EQ(r.solution.makespan, 2);
  EXPECT_EQ(r.solution.cost, 4);
}

// The makespan is set by robot 1's long way; robot 0, two cells from its target, must wait
// for the remaining steps (waiting costs nothing, moving does).
TEST(TcfR2t, ForcesWaiting) {
  const GridProblem p = make_problem(8, 2, {{0, 0}, {0, 1}}, {{2, 0}, {7, 1}});
  const TcfR2tResult r = solve_checked(p);
  EXPECT_EQ(r.solution.makespan, 7);
  EXPECT_EQ(r.solution.assignment, (std::vector<int>{0, 1}));
  EXPECT_EQ(waits(r.solution.paths[0]), 5);
  EXPECT_EQ(waits(r.solution.paths[1]), 0);
  EXPECT_EQ(r.solution.cost, 9);
}

// Robots that already stand on targets (in the other order) stay: anonymous robots are never
// exchanged, with either edge expansion.
TEST(TcfR2t, RobotsOnEachOthersTargetsStay) {
  const GridProblem p = make_problem(2, 1, {{0, 0}, {1, 0}}, {{1, 0}, {0, 0}});
  const TcfR2tResult r = solve_checked(p);
  EXPECT_EQ(r.solution.makespan, 0);
  EXPECT_EQ(r.solution.assignment, (std::vector<int>{1, 0}));
  const TcfR2tResult gadget = solve_checked(p, {.expansion = EdgeExpansion::kPaperGadget});
  EXPECT_EQ(gadget.solution.assignment, (std::vector<int>{1, 0}));
}

TEST(TcfR2t, RefusesInvalidProblems) {
  TcfR2tSolver solver;
  EXPECT_EQ(solver.solve(make_problem(3, 1, {}, {})).error().message, "no robots");
  EXPECT_EQ(solver.solve(make_problem(3, 1, {{0, 0}}, {{1, 0}, {2, 0}})).error().message,
            "1 robots but 2 targets");
  EXPECT_EQ(solver.solve(make_problem(3, 1, {{0, 0}, {0, 0}}, {{1, 0}, {2, 0}})).error().message,
            "robot 1 shares cell (0, 0) with another robot after rounding");
  EXPECT_FALSE(solver.solve(make_problem(3, 1, {{0, 0}}, {{5, 0}})).ok());
  GridProblem zero_cost = make_problem(3, 1, {{0, 0}}, {{2, 0}});
  zero_cost.dx_max = 0;
  EXPECT_EQ(solver.solve(zero_cost).error().message, "dx_max must be >= 1");
  GridProblem huge_cost = make_problem(3, 1, {{0, 0}}, {{2, 0}});
  huge_cost.dx_max = std::int64_t{1} << 31;
  EXPECT_EQ(solver.solve(huge_cost).error().message, "dx_max must be <= 2^22");
  EXPECT_EQ(solver.solve(make_problem(4096, 2048, {{0, 0}}, {{1, 0}})).error().message,
            "the grid has more than 2^22 vertices");
  // A long corridor: the robot's distance needs a network beyond the size limit.
  const Result<TcfR2tResult> too_far =
      solver.solve(make_problem(4000, 1000, {{0, 0}}, {{3999, 999}}));
  ASSERT_FALSE(too_far.ok());
  EXPECT_NE(too_far.error().message.find("2^24 nodes"), std::string::npos)
      << too_far.error().message;
}

TEST(TcfR2t, MetricPathsFollowTheGridFrame) {
  GridOptions options;
  options.cell_x = 0.5;
  options.cell_y = 0.25;
  const Result<GridInstance> instance =
      make_grid_problem({{1.0, 2.0}, {1.5, 2.0}}, {{3.0, 2.25}, {3.5, 2.25}}, options);
  ASSERT_TRUE(instance.ok());
  const TcfR2tResult r = solve_checked(instance->problem);
  const auto paths = metric_paths(instance->frame, r.solution);
  ASSERT_EQ(paths.size(), 2U);
  EXPECT_TRUE(paths[0].front().isApprox(Eigen::Vector2d(1.0, 2.0)));
  EXPECT_TRUE(paths[1].front().isApprox(Eigen::Vector2d(1.5, 2.0)));
  for (const auto& path : paths) EXPECT_NEAR(path.back().y(), 2.25, 1e-12);
}

// Random instances: every solution is conflict-free; its makespan is the smallest feasible
// horizon and its cost the least at that horizon, both confirmed by LEMON on the same network;
// every search strategy gives the same makespan and cost.
TEST(TcfR2t, RandomInstancesAreOptimalForTheirHorizon) {
  std::mt19937 rng(20261212);
  for (int trial = 0; trial < 60; ++trial) {
    const int width = std::uniform_int_distribution<int>(2, 9)(rng);
    const int height = std::uniform_int_distribution<int>(1, 5)(rng);
    const int cells = width * height;
    const int n = std::uniform_int_distribution<int>(1, std::min(10, cells / 2))(rng);
    std::vector<int> ids(static_cast<std::size_t>(cells));
    for (int i = 0; i < cells; ++i) ids[static_cast<std::size_t>(i)] = i;
    std::shuffle(ids.begin(), ids.end(), rng);
    std::vector<GridPoint> robots;
    std::vector<GridPoint> targets;
    const GridGraph grid(width, height);
    for (int i = 0; i < n; ++i) robots.push_back(grid.point(ids[static_cast<std::size_t>(i)]));
    std::shuffle(ids.begin(), ids.end(), rng);  // targets may overlap robots' cells
    for (int i = 0; i < n; ++i) targets.push_back(grid.point(ids[static_cast<std::size_t>(i)]));
    const GridProblem p = make_problem(width, height, robots, targets);
    SCOPED_TRACE("trial " + std::to_string(trial));

    const TcfR2tResult r = solve_checked(p);
    const int horizon = r.solution.makespan;
    EXPECT_GE(horizon, bottleneck_lower_bound(p));

    TimeExpandedNetwork network;
    network.build(p, horizon);
    EXPECT_EQ(testing::lemon_min_cost(network.flow_network(), network.source(), network.sink(), n),
              r.solution.cost);
    if (horizon > 0) {
      network.build(p, horizon - 1);
      EXPECT_LT(testing::lemon_max_flow(network.flow_network(), network.source(), network.sink()),
                n)
          << "a shorter horizon was feasible";
    }
    for (HorizonSearch search : {HorizonSearch::kLinear, HorizonSearch::kDoublingBisection}) {
      for (bool lower_bound : {false, true}) {
        for (EdgeExpansion expansion : {EdgeExpansion::kPaperGadget, EdgeExpansion::kDirectArcs}) {
          // solve_checked runs the conflict checker: direct arcs never yield a swap.
          const TcfR2tResult other = solve_checked(p, {search, lower_bound, expansion});
          EXPECT_EQ(other.solution.makespan, horizon);
          EXPECT_EQ(other.solution.cost, r.solution.cost);
        }
      }
    }
  }
}

TEST(TcfR2t, DoublingTriesFewerHorizonsThanTheLinearSearchFromZero) {
  // Eight robots in two columns moving to one column far ahead: T is large.
  std::vector<GridPoint> robots;
  std::vector<GridPoint> targets;
  for (int i = 0; i < 8; ++i) robots.push_back({i / 2, i % 2});
  for (int i = 0; i < 8; ++i) targets.push_back({12 + i, 0});
  const GridProblem p = make_problem(20, 2, robots, targets);
  const TcfR2tResult paper = solve_checked(p, {HorizonSearch::kLinear, false});
  const TcfR2tResult fast = solve_checked(p, {HorizonSearch::kDoublingBisection, true});
  EXPECT_EQ(paper.solution.makespan, fast.solution.makespan);
  EXPECT_EQ(paper.solution.cost, fast.solution.cost);
  EXPECT_EQ(paper.statistics.horizons_tried, paper.solution.makespan + 1);
  EXPECT_LT(fast.statistics.horizons_tried, paper.statistics.horizons_tried);
}

// A random problem of n robots on a width x height grid (targets may share cells with robots).
GridProblem random_problem(std::mt19937& rng, int width, int height, int n) {
  const GridGraph grid(width, height);
  std::vector<int> ids(static_cast<std::size_t>(grid.vertex_count()));
  for (int i = 0; i < grid.vertex_count(); ++i) ids[static_cast<std::size_t>(i)] = i;
  std::vector<GridPoint> robots;
  std::vector<GridPoint> targets;
  std::shuffle(ids.begin(), ids.end(), rng);
  for (int i = 0; i < n; ++i) robots.push_back(grid.point(ids[static_cast<std::size_t>(i)]));
  std::shuffle(ids.begin(), ids.end(), rng);
  for (int i = 0; i < n; ++i) targets.push_back(grid.point(ids[static_cast<std::size_t>(i)]));
  return make_problem(width, height, robots, targets);
}

// Tiny grids: an exhaustive search over joint configurations (sharing no code with TCF-R2T)
// finds no plan one step shorter, and none cheaper at TCF-R2T's horizon.
TEST(TcfR2t, MatchesExhaustiveSearchOnTinyGrids) {
  std::mt19937 rng(7);
  int checked = 0;
  for (int trial = 0; trial < 80; ++trial) {
    const int width = std::uniform_int_distribution<int>(2, 4)(rng);
    const int height = std::uniform_int_distribution<int>(1, 3)(rng);
    const int n = std::uniform_int_distribution<int>(1, std::min(3, width * height - 1))(rng);
    const GridProblem p = random_problem(rng, width, height, n);
    SCOPED_TRACE("trial " + std::to_string(trial));
    const TcfR2tResult r = solve_checked(p);
    if (r.solution.makespan > testing::ExhaustiveLimits{}.max_horizon) continue;
    const auto at = testing::solve_exhaustive(p, r.solution.makespan);
    ASSERT_TRUE(at.ok()) << at.error().message;
    ASSERT_TRUE(at->feasible);
    EXPECT_EQ(at->cost, r.solution.cost);
    if (r.solution.makespan > 0) {
      const auto shorter = testing::solve_exhaustive(p, r.solution.makespan - 1);
      ASSERT_TRUE(shorter.ok()) << shorter.error().message;
      EXPECT_FALSE(shorter->feasible);
    }
    ++checked;
  }
  EXPECT_GT(checked, 60);
}

// TCF-R2T and the Hungarian-based baseline agree on feasibility: whenever the baseline finds a
// conflict-free solution TCF-R2T finds one too, never with a longer makespan, and TCF-R2T always
// finds one (anonymous robots on a connected grid).
TEST(TcfR2t, AgreesWithTheHungarianBaselineOnFeasibility) {
  std::mt19937 rng(99);
  int baseline_found = 0;
  for (int trial = 0; trial < 100; ++trial) {
    const int width = std::uniform_int_distribution<int>(2, 10)(rng);
    const int height = std::uniform_int_distribution<int>(1, 5)(rng);
    const int n = std::uniform_int_distribution<int>(1, std::min(12, width * height / 2))(rng);
    const GridProblem p = random_problem(rng, width, height, n);
    SCOPED_TRACE("trial " + std::to_string(trial));
    const TcfR2tResult r = solve_checked(p);
    HungarianBaselineOptions options;
    options.max_assignments = 200;
    const auto baseline = solve_hungarian_baseline(p, options);
    ASSERT_TRUE(baseline.ok()) << baseline.error().message;
    if (!baseline->found) continue;
    ++baseline_found;
    EXPECT_TRUE(check_solution(p, baseline->solution).ok());
    EXPECT_LE(r.solution.makespan, baseline->solution.makespan);
  }
  EXPECT_GT(baseline_found, 30);
}

}  // namespace
}  // namespace react::assignment
