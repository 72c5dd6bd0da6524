#include "react/assignment/conflict_checker.hpp"

#include <gtest/gtest.h>

namespace react::assignment {
namespace {

// Two robots side by side moving one cell forward.
GridProblem two_lanes() {
  GridProblem p;
  p.grid = GridGraph(3, 2);
  p.dx_max = 2;
  p.robots = {{0, 0}, {0, 1}};
  p.targets = {{1, 0}, {1, 1}};
  return p;
}

GridSolution straight(const GridProblem& p) {
  GridSolution s;
  s.assignment = {0, 1};
  s.paths = {{{0, 0}, {1, 0}}, {{0, 1}, {1, 1}}};
  s.makespan = 1;
  summarize(p, s);
  return s;
}

TEST(ConflictChecker, AcceptsAValidSolution) {
  const GridProblem p = two_lanes();
  const GridSolution s = straight(p);
  EXPECT_EQ(s.cost, 2);
  EXPECT_EQ(s.column_changes, 0);
  const ConflictReport report = check_solution(p, s);
  EXPECT_TRUE(report.ok()) << report.problems.front();
}

TEST(ConflictChecker, FindsVertexConflicts) {
  GridProblem p;
  p.grid = GridGraph(3, 2);
  p.dx_max = 2;
  p.robots = {{0, 0}, {2, 0}};
  p.targets = {{1, 0}, {1, 1}};
  GridSolution s;
  s.assignment = {0, 1};
  s.paths = {{{0, 0}, {1, 0}, {1, 0}}, {{2, 0}, {1, 0}, {1, 1}}};  // both at (1, 0) at t = 1
  s.makespan = 2;
  summarize(p, s);
  const ConflictReport report = check_solution(p, s);
  EXPECT_EQ(report.vertex_conflicts, 1);
  ASSERT_EQ(report.problems.size(), 1U);
  EXPECT_EQ(report.problems[0], "robots 0 and 1 share (1, 0) at t = 1");
}

TEST(ConflictChecker, FindsSwapConflicts) {
  GridProblem p;
  p.grid = GridGraph(2, 1);
  p.robots = {{0, 0}, {1, 0}};
  p.targets = {{1, 0}, {0, 0}};
  GridSolution s;
  s.assignment = {0, 1};
  s.paths = {{{0, 0}, {1, 0}}, {{1, 0}, {0, 0}}};
  s.makespan = 1;
  summarize(p, s);
  const ConflictReport report = check_solution(p, s);
  EXPECT_EQ(report.swap_conflicts, 1);
  EXPECT_EQ(report.vertex_conflicts, 0);
}

TEST(ConflictChecker, FindsBrokenPathsAndBookkeeping) {
  const GridProblem p = two_lanes();
  GridSolution jump = straight(p);
  jump.paths[0] = {{0, 0}, {2, 0}};
  EXPECT_FALSE(check_solution(p, jump).ok());

  GridSolution wrong_end = straight(p);
  wrong_end.assignment = {1, 0};
  EXPECT_FALSE(check_solution(p, wrong_end).ok());

  GridSolution twice = straight(p);
  twice.assignment = {0, 0};
  EXPECT_FALSE(check_solution(p, twice).ok());

  GridSolution short_path = straight(p);
  short_path.paths[1].pop_back();
  EXPECT_FALSE(check_solution(p, short_path).ok());

  GridSolution negative = straight(p);
  negative.makespan = -1;
  negative.paths = {{}, {}};
  const ConflictReport negative_report = check_solution(p, negative);
  ASSERT_FALSE(negative_report.ok());
  EXPECT_EQ(negative_report.problems[0], "makespan -1 is negative");

  GridSolution wrong_cost = straight(p);
  wrong_cost.cost = 1;
  const ConflictReport report = check_solution(p, wrong_cost);
  ASSERT_EQ(report.problems.size(), 1U);
  EXPECT_EQ(report.problems[0], "reported cost 1, the paths cost 2");
}

}  // namespace
}  // namespace react::assignment
