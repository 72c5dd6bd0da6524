#pragma once

#include <cstdint>

#include "react/assignment/grid_problem.hpp"
#include "react/core/result.hpp"

// An exact reference solver for TINY conflict-free assignment problems, for tests only: the
// ground truth that TCF-R2T (paper Sec. III) and the Hungarian-based baseline are checked against.
// It shares no code with either solver: it enumerates joint configurations.
namespace react::assignment::testing {

struct ExhaustiveResult {
  // Some conflict-free joint plan of exactly `horizon` steps puts every robot on a distinct
  // target.
  bool feasible = false;
  // The minimum total cost (sum of move_cost, paper Sec. III) over all such plans.
  std::int64_t cost = 0;
  // One optimal plan: makespan == horizon, assignment from the robots' final cells,
  // summarize()d. Empty unless feasible.
  GridSolution plan;
  // Joint configurations stored over all layers (for sizing tests).
  std::int64_t states = 0;
};

// Limits that keep the enumeration tiny.
struct ExhaustiveLimits {
  int max_robots = 4;
  int max_vertices = 12;
  int max_horizon = 8;
};

// Shortest path over joint configurations, layer by layer: the state at time t is the tuple of
// robot vertices (pairwise distinct); a transition lets every robot stay or move to a
// 4-neighbour, forbidding vertex conflicts (two robots on one vertex at t + 1) and swap
// conflicts (two robots exchanging vertices along one edge); it costs the sum of move_cost.
// The answer is the cheapest state at t = horizon whose vertices are exactly the targets.
// Ties are broken deterministically (smallest joint configuration, first parent found).
// Errors: the problem fails validate(), horizon < 0, or the instance exceeds `limits`.
Result<ExhaustiveResult> solve_exhaustive(const GridProblem& problem, int horizon,
                                          const ExhaustiveLimits& limits = {});

}  // namespace react::assignment::testing
