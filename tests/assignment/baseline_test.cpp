#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <random>
#include <set>
#include <vector>

#include "exhaustive.hpp"
#include "react/assignment/conflict_checker.hpp"
#include "react/assignment/grid_astar.hpp"
#include "react/assignment/hungarian.hpp"
#include "react/assignment/hungarian_baseline.hpp"

namespace react::assignment {
namespace {

GridProblem make_problem(int width, int height, std::vector<GridPoint> robots,
                         std::vector<GridPoint> targets) {
  GridProblem p;
  p.grid = GridGraph(width, height);
  p.dx_max = std::max(1, width - 1);
  p.robots = std::move(robots);
  p.targets = std::move(targets);
  return p;
}

GridProblem random_problem(std::mt19937& rng, int width, int height, int robots) {
  std::vector<int> cells(static_cast<std::size_t>(width * height));
  std::iota(cells.begin(), cells.end(), 0);
  GridProblem p = make_problem(width, height, {}, {});
  std::shuffle(cells.begin(), cells.end(), rng);
  for (int i = 0; i < robots; ++i)
    p.robots.push_back(p.grid.point(cells[static_cast<std::size_t>(i)]));
  std::shuffle(cells.begin(), cells.end(), rng);
  for (int i = 0; i < robots; ++i) {
    p.targets.push_back(p.grid.point(cells[static_cast<std::size_t>(i)]));
  }
  return p;
}

// The minimum of sum_i free_path_cost(robot i, target perm(i)) over all permutations.
std::int64_t brute_force_assignment_cost(const GridProblem& p) {
  std::vector<int> perm(p.robots.size());
  std::iota(perm.begin(), perm.end(), 0);
  std::int64_t best = -1;
  do {
    std::int64_t cost = 0;
    for (std::size_t i = 0; i < perm.size(); ++i) {
      cost += free_path_cost(p, p.robots[i], p.targets[static_cast<std::size_t>(perm[i])]);
    }
    if (best < 0 || cost < best) best = cost;
  } while (std::next_permutation(perm.begin(), perm.end()));
  return best;
}

// The baseline's candidate for an assignment: A* paths padded to the longest.
GridSolution padded_astar_solution(const GridProblem& p, const std::vector<int>& assignment) {
  GridAStar astar(p);
  GridSolution s;
  s.assignment = assignment;
  std::size_t length = 0;
  for (std::size_t i = 0; i < p.robots.size(); ++i) {
    s.paths.push_back(
        astar.find_path(p.robots[i], p.targets[static_cast<std::size_t>(assignment[i])])->vertices);
    length = std::max(length, s.paths.back().size());
  }
  for (std::vector<GridPoint>& path : s.paths) path.resize(length, path.back());
  s.makespan = static_cast<int>(length) - 1;
  summarize(p, s);
  return s;
}

std::string first_problem(const ConflictReport& report) {
  return report.ok() ? std::string() : report.problems.front();
}

// A merge of two columns into one (w = 3, h = 2, dx_max = 2): robots A (0,0), B (0,1),
// C (1,0); targets G0 (0,0), G1 (1,1), G2 (2,1).
//   costs   G0 G1 G2
//     A      0  3  4
//     B      2  1  2
//     C      1  2  3
// Both optimal assignments (A,B,C) -> (G0,G1,G2) and (G0,G2,G1) cost 4, and in both C's
// lateral-first A* path (1,0) -> (1,1) meets B on (1,1) at t = 1. Of the two assignments of
// cost 6, (G2,G1,G0) has A and B on (1,1) at t = 2; (G1,G2,G0) is conflict-free.
GridProblem merge_problem() {
  return make_problem(3, 2, {{0, 0}, {0, 1}, {1, 0}}, {{0, 0}, {1, 1}, {2, 1}});
}

TEST(HungarianBaseline, MovesOnWhenTheHungarianOptimumConflicts) {
  const GridProblem p = merge_problem();

  // Independently of the baseline: the Hungarian optimum's padded A* paths conflict.
  CostMatrix costs(3);
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      costs.set(i, j,
                free_path_cost(p, p.robots[static_cast<std::size_t>(i)],
                               p.targets[static_cast<std::size_t>(j)]));
    }
  }
  const Result<HungarianSolution> optimum = solve_hungarian(costs);
  ASSERT_TRUE(optimum.ok() && optimum->feasible);
  EXPECT_EQ(optimum->assignment.cost, 4);
  const ConflictReport optimum_report =
      check_solution(p, padded_astar_solution(p, optimum->assignment.col_of_row));
  EXPECT_EQ(optimum_report.vertex_conflicts, 1) << first_problem(optimum_report);

  const Result<HungarianBaselineResult> result = solve_hungarian_baseline(p);
  ASSERT_TRUE(result.ok()) << result.error().message;
  ASSERT_TRUE(result->found);
  EXPECT_FALSE(result->cap_hit);
  EXPECT_FALSE(result->exhausted);
  EXPECT_EQ(result->optimal_assignment_cost, 4);
  // Both cost-4 assignments were tried; the conflicting cost-6 one may come before the good one.
  EXPECT_GE(result->assignments_tried, 3);
  EXPECT_LE(result->assignments_tried, 4);
  const GridSolution& s = result->solution;
  EXPECT_EQ(s.assignment, (std::vector<int>{1, 2, 0}));
  EXPECT_EQ(s.cost, 6);
  EXPECT_EQ(s.makespan, 2);
  EXPECT_EQ(s.column_changes, 1);  // A (0,0) -> (0,1); B and C stay in their columns
  EXPECT_EQ(s.paths[0], (std::vector<GridPoint>{{0, 0}, {0, 1}, {1, 1}}));
  EXPECT_EQ(s.paths[1], (std::vector<GridPoint>{{0, 1}, {1, 1}, {2, 1}}));
  EXPECT_EQ(s.paths[2], (std::vector<GridPoint>{{1, 0}, {0, 0}, {0, 0}}));
  const ConflictReport report = check_solution(p, s);
  EXPECT_TRUE(report.ok()) << first_problem(report);

  // The exact optimum of the same horizon is cheaper: C can go (1,0) -> (2,0) -> (2,1) instead;
  // the baseline only ever tries one path per (robot, target).
  const Result<testing::ExhaustiveResult> exact = testing::solve_exhaustive(p, 2);
  ASSERT_TRUE(exact.ok()) << exact.error().message;
  ASSERT_TRUE(exact->feasible);
  EXPECT_EQ(exact->cost, 4);
}

TEST(HungarianBaseline, ReportsTheCapInsteadOfAConflictingSolution) {
  const GridProblem p = merge_problem();
  for (int cap : {1, 2}) {
    HungarianBaselineOptions options;
    options.max_assignments = cap;
    const Result<HungarianBaselineResult> result = solve_hungarian_baseline(p, options);
    ASSERT_TRUE(result.ok()) << result.error().message;
    EXPECT_FALSE(result->found);
    EXPECT_TRUE(result->cap_hit);
    EXPECT_FALSE(result->exhausted);
    EXPECT_EQ(result->assignments_tried, cap);
    EXPECT_EQ(result->optimal_assignment_cost, 4);
    EXPECT_TRUE(result->solution.paths.empty());
    EXPECT_TRUE(result->solution.assignment.empty());
  }
  HungarianBaselineOptions enough;
  enough.max_assignments = 4;
  EXPECT_TRUE(solve_hungarian_baseline(p, enough)->found);
}

TEST(HungarianBaseline, ReportsExhaustionWhenEveryAssignmentConflicts) {
  // 3 x 3, dx_max = 2: robots (1,0) and (1,2), targets (0,1) and (2,1). Either way both
  // lateral-first A* paths go through the centre (1,1) at t = 1.
  const GridProblem p = make_problem(3, 3, {{1, 0}, {1, 2}}, {{0, 1}, {2, 1}});
  const Result<HungarianBaselineResult> result = solve_hungarian_baseline(p);
  ASSERT_TRUE(result.ok());
  EXPECT_FALSE(result->found);
  EXPECT_TRUE(result->exhausted);
  EXPECT_FALSE(result->cap_hit);
  EXPECT_EQ(result->assignments_tried, 2);
  EXPECT_EQ(result->optimal_assignment_cost, 6);
  // Conflict-free plans exist (around the centre), at the same cost.
  const Result<testing::ExhaustiveResult> exact = testing::solve_exhaustive(p, 2);
  ASSERT_TRUE(exact->feasible);
  EXPECT_EQ(exact->cost, 6);

  // With the lateral moves last the paths go round the centre: (1,0) -> (0,0) -> (0,1) and
  // (1,2) -> (2,2) -> (2,1); the Hungarian optimum is conflict-free at once.
  HungarianBaselineOptions last;
  last.lateral_moves = LateralMoves::kLast;
  const Result<HungarianBaselineResult> round = solve_hungarian_baseline(p, last);
  ASSERT_TRUE(round.ok());
  ASSERT_TRUE(round->found);
  EXPECT_EQ(round->assignments_tried, 1);
  EXPECT_EQ(round->solution.cost, 6);
  EXPECT_EQ(round->solution.paths[0], (std::vector<GridPoint>{{1, 0}, {0, 0}, {0, 1}}));
  EXPECT_EQ(round->solution.paths[1], (std::vector<GridPoint>{{1, 2}, {2, 2}, {2, 1}}));
  EXPECT_TRUE(check_solution(p, round->solution).ok());
}

TEST(HungarianBaseline, EverySolutionPassesTheCheckerOnRandomInstances) {
  std::mt19937 rng(2024);
  int found = 0;
  int moved_on = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const int width = 2 + static_cast<int>(rng() % 6);
    const int height = 1 + static_cast<int>(rng() % 4);
    const int robots = 1 + static_cast<int>(rng() % std::min(6, width * height));
    const GridProblem p = random_problem(rng, width, height, robots);
    HungarianBaselineOptions options;
    options.lateral_moves = trial % 2 == 0 ? LateralMoves::kFirst : LateralMoves::kLast;
    const Result<HungarianBaselineResult> result = solve_hungarian_baseline(p, options);
    ASSERT_TRUE(result.ok()) << result.error().message;
    EXPECT_EQ(result->optimal_assignment_cost, brute_force_assignment_cost(p));
    EXPECT_NE(result->found, result->cap_hit || result->exhausted);
    if (!result->found) continue;
    ++found;
    if (result->assignments_tried > 1) ++moved_on;
    const GridSolution& s = result->solution;
    const ConflictReport report = check_solution(p, s);
    EXPECT_TRUE(report.ok()) << "trial " << trial << ": " << first_problem(report);
    // Every A* path is a cheapest one, so the cost is that of the assignment.
    std::int64_t assignment_cost = 0;
    int longest = 0;
    for (std::size_t i = 0; i < p.robots.size(); ++i) {
      const GridPoint target = p.targets[static_cast<std::size_t>(s.assignment[i])];
      assignment_cost += free_path_cost(p, p.robots[i], target);
      longest = std::max(longest, manhattan(p.robots[i], target));
    }
    EXPECT_EQ(s.cost, assignment_cost);
    EXPECT_GE(s.cost, result->optimal_assignment_cost);
    EXPECT_EQ(s.makespan, longest);  // padded to the longest path, no more
  }
  EXPECT_GT(found, 250);
  EXPECT_GT(moved_on, 10);  // the random cases exercise the Murty loop
}

TEST(HungarianBaseline, NeverBeatsTheExactOptimumOfItsHorizon) {
  std::mt19937 rng(77);
  int compared = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const int width = 2 + static_cast<int>(rng() % 3);
    const int height = 1 + static_cast<int>(rng() % 3);
    const int robots = 2 + static_cast<int>(rng() % 2);
    if (robots > width * height) continue;
    const GridProblem p = random_problem(rng, width, height, robots);
    const Result<HungarianBaselineResult> result = solve_hungarian_baseline(p);
    ASSERT_TRUE(result.ok());
    if (!result->found || result->solution.makespan > 6) continue;
    const Result<testing::ExhaustiveResult> exact =
        testing::solve_exhaustive(p, result->solution.makespan);
    ASSERT_TRUE(exact.ok()) << exact.error().message;
    ASSERT_TRUE(exact->feasible);  // the baseline's plan is one of the candidates
    EXPECT_LE(exact->cost, result->solution.cost);
    EXPECT_GE(exact->cost, result->optimal_assignment_cost);
    ++compared;
  }
  EXPECT_GT(compared, 30);
}

TEST(HungarianBaseline, RejectsBadInput) {
  const GridProblem good = make_problem(3, 2, {{0, 0}, {1, 0}}, {{2, 1}, {0, 1}});
  ASSERT_TRUE(solve_hungarian_baseline(good).ok());

  GridProblem mismatched = good;
  mismatched.targets.pop_back();
  EXPECT_FALSE(solve_hungarian_baseline(mismatched).ok());

  GridProblem empty = good;
  empty.robots.clear();
  empty.targets.clear();
  EXPECT_FALSE(solve_hungarian_baseline(empty).ok());

  GridProblem duplicate_robots = good;
  duplicate_robots.robots[1] = duplicate_robots.robots[0];
  EXPECT_FALSE(solve_hungarian_baseline(duplicate_robots).ok());

  GridProblem duplicate_targets = good;
  duplicate_targets.targets[1] = duplicate_targets.targets[0];
  EXPECT_FALSE(solve_hungarian_baseline(duplicate_targets).ok());

  GridProblem outside = good;
  outside.robots[0] = {3, 0};
  const Result<HungarianBaselineResult> outside_result = solve_hungarian_baseline(outside);
  ASSERT_FALSE(outside_result.ok());
  EXPECT_NE(outside_result.error().message.find("outside"), std::string::npos)
      << outside_result.error().message;

  GridProblem negative = good;
  negative.targets[0] = {0, -1};
  EXPECT_FALSE(solve_hungarian_baseline(negative).ok());

  GridProblem bad_dx = good;
  bad_dx.dx_max = 0;
  EXPECT_FALSE(solve_hungarian_baseline(bad_dx).ok());

  HungarianBaselineOptions no_tries;
  no_tries.max_assignments = 0;
  EXPECT_FALSE(solve_hungarian_baseline(good, no_tries).ok());
}

// The dedicated conflict check agrees with check_solution on random padded paths, conflicting
// ones included (random walks on a small grid collide often).
TEST(PaddedPathChecker, AgreesWithCheckSolution) {
  std::mt19937 rng(31);
  int conflicting = 0;
  int swaps = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    const int width = 1 + static_cast<int>(rng() % 4);
    const int height = 1 + static_cast<int>(rng() % 3);
    const int robots = 1 + static_cast<int>(rng() % std::min(4, width * height));
    GridProblem p = random_problem(rng, width, height, robots);
    // Random walks of random lengths; their end cells become the targets.
    std::vector<std::vector<int>> walks(p.robots.size());
    std::set<GridPoint> ends;
    for (std::size_t i = 0; i < p.robots.size(); ++i) {
      GridPoint at = p.robots[i];
      walks[i].push_back(p.grid.index(at));
      const int steps = static_cast<int>(rng() % 5);
      for (int k = 0; k < steps; ++k) {
        const GridPoint options[5] = {
            at, {at.x + 1, at.y}, {at.x - 1, at.y}, {at.x, at.y + 1}, {at.x, at.y - 1}};
        const GridPoint next = options[rng() % 5];
        if (p.grid.contains(next)) at = next;
        walks[i].push_back(p.grid.index(at));
      }
      ends.insert(at);
    }
    if (ends.size() != p.robots.size()) continue;  // targets must be distinct
    GridSolution s;
    std::size_t length = 0;
    for (const std::vector<int>& walk : walks) length = std::max(length, walk.size());
    for (std::size_t i = 0; i < p.robots.size(); ++i) {
      p.targets[i] = p.grid.point(walks[i].back());
      s.assignment.push_back(static_cast<int>(i));
      std::vector<GridPoint> path;
      for (int v : walks[i]) path.push_back(p.grid.point(v));
      path.resize(length, path.back());
      s.paths.push_back(path);
    }
    s.makespan = static_cast<int>(length) - 1;
    summarize(p, s);
    const ConflictReport report = check_solution(p, s);
    std::vector<const std::vector<int>*> pointers;
    for (const std::vector<int>& walk : walks) pointers.push_back(&walk);
    PaddedPathChecker checker(p.grid);
    EXPECT_EQ(checker.conflict_free(pointers), report.ok())
        << "trial " << trial << ": " << first_problem(report);
    // A second call on the same object (stamps carried over) gives the same verdict.
    EXPECT_EQ(checker.conflict_free(pointers), report.ok());
    if (!report.ok()) ++conflicting;
    if (report.swap_conflicts > 0 && report.vertex_conflicts == 0) ++swaps;
  }
  EXPECT_GT(conflicting, 100);
  EXPECT_GT(swaps, 10);
}

TEST(PaddedPathChecker, HeadOnSwapAndFollowing) {
  const GridGraph grid(3, 1);
  PaddedPathChecker checker(grid);
  const std::vector<int> right{0, 1};
  const std::vector<int> left{1, 0};
  EXPECT_FALSE(checker.conflict_free({&right, &left}));  // swap along edge 0 - 1
  const std::vector<int> follow{1, 2};
  EXPECT_TRUE(checker.conflict_free({&right, &follow}));  // moving into a cell being vacated
  const std::vector<int> wait_then_enter{2, 2, 1};
  const std::vector<int> pass{0, 1, 2};
  EXPECT_FALSE(checker.conflict_free({&pass, &wait_then_enter}));  // swap at t = 1 -> 2
  const std::vector<int> short_path{1};
  const std::vector<int> through{0, 1, 2};
  EXPECT_FALSE(checker.conflict_free({&short_path, &through}));  // (1) occupied at t = 1
}

// --- The exhaustive reference solver -------------------------------------------------------

using testing::ExhaustiveResult;
using testing::solve_exhaustive;

// Some robot stays on a cell that is not its final one, i.e. waits before arriving.
bool waits_before_arriving(const GridSolution& s) {
  for (const std::vector<GridPoint>& path : s.paths) {
    for (std::size_t t = 1; t < path.size(); ++t) {
      if (path[t] != path[t - 1]) continue;
      for (std::size_t later = t + 1; later < path.size(); ++later) {
        if (path[later] != path[t]) return true;
      }
    }
  }
  return false;
}

TEST(Exhaustive, RobotsMustWait) {
  // 3 x 3, dx_max = 2: robots A (0,0), B (1,1), C (2,2); targets (1,0), (2,0), (2,1).
  //   costs  (1,0) (2,0) (2,1)
  //     A      1     2     4
  //     B      2     3     1
  //     C      5     4     2
  // T = 1 is infeasible: no robot is next to (2,0). The cost-6 assignments at T = 2:
  //  (1,0),(2,0),(2,1): B reaches (2,0) via (1,0) or (2,1) at t = 1, so A resp. C, one step from
  //    its target, must wait at t = 1;
  //  (1,0),(2,1),(2,0): C's only 2-step path (2,2),(2,1),(2,0) holds (2,1) at t = 1: B waits;
  //  (2,0),(1,0),(2,1): A's only path holds (1,0) at t = 1; B, one step away, waits.
  // So the optimum at T = 2 is 6 and every optimal plan waits.
  const GridProblem p = make_problem(3, 3, {{0, 0}, {1, 1}, {2, 2}}, {{1, 0}, {2, 0}, {2, 1}});
  EXPECT_FALSE(solve_exhaustive(p, 0)->feasible);
  EXPECT_FALSE(solve_exhaustive(p, 1)->feasible);
  const Result<ExhaustiveResult> result = solve_exhaustive(p, 2);
  ASSERT_TRUE(result.ok()) << result.error().message;
  ASSERT_TRUE(result->feasible);
  EXPECT_EQ(result->cost, 6);
  EXPECT_EQ(result->plan.cost, 6);
  EXPECT_EQ(result->plan.makespan, 2);
  EXPECT_TRUE(waits_before_arriving(result->plan));
  const ConflictReport report = check_solution(p, result->plan);
  EXPECT_TRUE(report.ok()) << first_problem(report);
  // The cost-6 lower bound stays optimal with more time.
  EXPECT_EQ(solve_exhaustive(p, 4)->cost, 6);
}

TEST(Exhaustive, FollowingIsAllowedAndSwapsAreNeverNeeded) {
  // Two robots in a 3-cell row, each target one cell to the right: they move together (the
  // rear robot enters the cell the front one is leaving), cost 2 in one step.
  const GridProblem follow = make_problem(3, 1, {{0, 0}, {1, 0}}, {{1, 0}, {2, 0}});
  const Result<ExhaustiveResult> together = solve_exhaustive(follow, 1);
  ASSERT_TRUE(together->feasible);
  EXPECT_EQ(together->cost, 2);
  EXPECT_EQ(together->plan.paths[0], (std::vector<GridPoint>{{0, 0}, {1, 0}}));
  EXPECT_EQ(together->plan.paths[1], (std::vector<GridPoint>{{1, 0}, {2, 0}}));
  EXPECT_EQ(together->plan.assignment, (std::vector<int>{0, 1}));

  // A 2-cell corridor whose targets are the robots' cells listed in the other order. Labelled
  // robots would have to swap head-on, which is forbidden; anonymously both simply stay: cost 0
  // at T = 0, and at T = 1 the plan is two waits.
  const GridProblem corridor = make_problem(2, 1, {{0, 0}, {1, 0}}, {{1, 0}, {0, 0}});
  for (int horizon : {0, 1}) {
    const Result<ExhaustiveResult> stay = solve_exhaustive(corridor, horizon);
    ASSERT_TRUE(stay->feasible);
    EXPECT_EQ(stay->cost, 0);
    EXPECT_EQ(stay->plan.assignment, (std::vector<int>{1, 0}));
    EXPECT_EQ(stay->plan.paths[0].back(), (GridPoint{0, 0}));
  }
}

TEST(Exhaustive, CrossingAtTheCentre) {
  // 3 x 3, dx_max = 2: robots (1,0) and (1,2), targets (0,1) and (2,1), every assignment costs
  // 3 + 3 = 6. The lateral-first routes of both robots pass the centre (1,1) at t = 1 (the
  // baseline gives up on this instance, see ReportsExhaustionWhenEveryAssignmentConflicts);
  // a corner route of the same cost, e.g. (1,2) -> (2,2) -> (2,1), avoids it. So T = 2, cost 6.
  const GridProblem p = make_problem(3, 3, {{1, 0}, {1, 2}}, {{0, 1}, {2, 1}});
  EXPECT_FALSE(solve_exhaustive(p, 1)->feasible);
  const Result<ExhaustiveResult> result = solve_exhaustive(p, 2);
  ASSERT_TRUE(result->feasible);
  EXPECT_EQ(result->cost, 6);
  EXPECT_EQ(result->plan.column_changes, 2);
  EXPECT_NE(result->plan.paths[0][1], result->plan.paths[1][1]);
  EXPECT_TRUE(check_solution(p, result->plan).ok());
}

TEST(Exhaustive, InfeasibleWhenTheHorizonIsTooShort) {
  // One robot 3 cells from its only target.
  const GridProblem far = make_problem(4, 1, {{0, 0}}, {{3, 0}});
  for (int t = 0; t < 3; ++t) EXPECT_FALSE(solve_exhaustive(far, t)->feasible) << t;
  const Result<ExhaustiveResult> reach = solve_exhaustive(far, 3);
  ASSERT_TRUE(reach->feasible);
  EXPECT_EQ(reach->cost, 3);
  // Waiting costs nothing: a longer horizon gives the same cost, the robot waits on its target.
  const Result<ExhaustiveResult> longer = solve_exhaustive(far, 5);
  EXPECT_EQ(longer->cost, 3);
  EXPECT_EQ(longer->plan.paths[0].back(), (GridPoint{3, 0}));
  EXPECT_EQ(longer->plan.paths[0].size(), 6U);

  // Robots already on the targets: T = 0 works at cost 0.
  const GridProblem home = make_problem(2, 2, {{0, 0}, {1, 1}}, {{1, 1}, {0, 0}});
  const Result<ExhaustiveResult> zero = solve_exhaustive(home, 0);
  ASSERT_TRUE(zero->feasible);
  EXPECT_EQ(zero->cost, 0);
}

TEST(Exhaustive, RejectsBadInputAndLargeInstances) {
  GridProblem bad = make_problem(3, 1, {{0, 0}, {0, 0}}, {{1, 0}, {2, 0}});
  EXPECT_FALSE(solve_exhaustive(bad, 2).ok());
  const GridProblem ok = make_problem(3, 1, {{0, 0}}, {{1, 0}});
  EXPECT_FALSE(solve_exhaustive(ok, -1).ok());
  EXPECT_FALSE(solve_exhaustive(ok, 9).ok());
  const GridProblem big = make_problem(5, 3, {{0, 0}}, {{1, 0}});
  EXPECT_FALSE(solve_exhaustive(big, 2).ok());
}

TEST(Exhaustive, PlansAreValidAndBoundedOnRandomInstances) {
  std::mt19937 rng(8);
  int feasible = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const int width = 2 + static_cast<int>(rng() % 2);
    const int height = 1 + static_cast<int>(rng() % 3);
    const int robots = 1 + static_cast<int>(rng() % 3);
    if (robots > width * height) continue;
    const GridProblem p = random_problem(rng, width, height, robots);
    const std::int64_t lower_bound = brute_force_assignment_cost(p);
    std::int64_t previous = -1;
    for (int horizon = 0; horizon <= 5; ++horizon) {
      const Result<ExhaustiveResult> result = solve_exhaustive(p, horizon);
      ASSERT_TRUE(result.ok()) << result.error().message;
      if (!result->feasible) {
        EXPECT_LT(previous, 0) << "feasibility is monotone in the horizon";
        continue;
      }
      ++feasible;
      EXPECT_GE(result->cost, lower_bound);
      if (previous >= 0) {
        EXPECT_LE(result->cost, previous);  // waiting is free
      }
      previous = result->cost;
      EXPECT_EQ(result->plan.makespan, horizon);
      EXPECT_EQ(result->plan.cost, result->cost);
      const ConflictReport report = check_solution(p, result->plan);
      EXPECT_TRUE(report.ok()) << first_problem(report);
    }
  }
  EXPECT_GT(feasible, 60);
}

}  // namespace
}  // namespace react::assignment
