#pragma once

#include <cstdint>
#include <vector>

#include "react/assignment/grid_astar.hpp"
#include "react/assignment/grid_problem.hpp"
#include "react/core/result.hpp"

// The Hungarian-based baseline the paper compares TCF-R2T with (Sec. V "Formation Generation
// Efficiency", Table "runtime comparison", ref. cai2023formation): assign robots to targets by
// the Hungarian algorithm, plan each robot's path independently with A*, check the paths for
// conflicts over time, and on a conflict move on to the next-best assignment (Murty's ranking)
// until a conflict-free one is found. It uses the same grid and cost model as TCF-R2T
// (grid_problem.hpp), so that the comparison is fair.
namespace react::assignment {

struct HungarianBaselineOptions {
  // The most assignments to try, in Murty's order starting with the Hungarian optimum; >= 1.
  int max_assignments = 10000;
  // The shape of each robot's A* path among its cheapest ones (grid_astar.hpp). It decides how
  // often the padded paths conflict, hence how many assignments the baseline tries.
  LateralMoves lateral_moves = LateralMoves::kFirst;
};

struct HungarianBaselineResult {
  // A conflict-free assignment was found; `solution` holds it.
  bool found = false;
  // The first conflict-free assignment in cost order, its A* paths padded to the makespan (robots
  // that arrive early wait on their target), summarize()d. Empty unless `found`.
  GridSolution solution;
  // Assignments whose paths were checked, including the conflict-free one.
  int assignments_tried = 0;
  // max_assignments assignments were tried and all had conflicts (there may be more).
  bool cap_hit = false;
  // Every assignment was tried and all had conflicts (only possible below the cap).
  bool exhausted = false;
  // The cost of the Hungarian optimum, sum_i free_path_cost(robot i, its target): a lower bound
  // on the cost of every solution; solution.cost equals the cost of its assignment.
  std::int64_t optimal_assignment_cost = 0;
};

// Runs the baseline: cost(i, j) = free_path_cost(robot i, target j); each robot's path to its
// target is GridAStar's (computed once per (robot, target) pair and cached across assignments);
// an assignment is accepted when its padded paths have no vertex conflict (two robots on one
// vertex at one time step) and no swap conflict (two robots exchanging vertices along one edge),
// the rules of check_solution. Errors: the problem fails validate(), or bad options.
Result<HungarianBaselineResult> solve_hungarian_baseline(
    const GridProblem& problem, const HungarianBaselineOptions& options = {});

// The baseline's early-exit conflict check of padded paths, exposed for tests. Paths are vertex
// indices of `grid` (GridGraph::index), one per robot, non-empty; a robot whose path is shorter
// than the longest waits on its last vertex. Agrees with check_solution's vertex and swap rules.
class PaddedPathChecker {
 public:
  explicit PaddedPathChecker(const GridGraph& grid);

  // True when no two robots share a vertex at a time step and no two swap along an edge.
  bool conflict_free(const std::vector<const std::vector<int>*>& paths);

 private:
  // Who occupies each vertex at time t (current) and t - 1 (previous), valid where the stamp
  // equals that time step's stamp.
  std::vector<int> owner_current_;
  std::vector<int> owner_previous_;
  std::vector<std::uint32_t> stamp_current_;
  std::vector<std::uint32_t> stamp_previous_;
  std::uint32_t stamp_ = 0;
};

}  // namespace react::assignment
