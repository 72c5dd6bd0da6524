#include "react/assignment/hungarian_baseline.hpp"

#include <algorithm>
#include <limits>
#include <string>
#include <utility>

#include "react/assignment/grid_astar.hpp"
#include "react/assignment/hungarian.hpp"
#include "react/assignment/murty.hpp"

namespace react::assignment {
namespace {

// The vertex of a padded path at time t: after its end the robot waits on its last vertex.
inline int vertex_at(const std::vector<int>& path, std::size_t t) {
  return t < path.size() ? path[t] : path.back();
}

}  // namespace

PaddedPathChecker::PaddedPathChecker(const GridGraph& grid) {
  const std::size_t vertices = static_cast<std::size_t>(grid.vertex_count());
  owner_current_.assign(vertices, -1);
  owner_previous_.assign(vertices, -1);
  stamp_current_.assign(vertices, 0);
  stamp_previous_.assign(vertices, 0);
}

bool PaddedPathChecker::conflict_free(const std::vector<const std::vector<int>*>& paths) {
  std::size_t length = 0;
  for (const std::vector<int>* path : paths) length = std::max(length, path->size());
  // Every time step takes a fresh stamp; clear the stamps before they could wrap around.
  if (stamp_ > std::numeric_limits<std::uint32_t>::max() - length - 2) {
    std::fill(stamp_current_.begin(), stamp_current_.end(), 0);
    std::fill(stamp_previous_.begin(), stamp_previous_.end(), 0);
    stamp_ = 0;
  }
  const std::size_t n = paths.size();
  for (std::size_t t = 0; t < length; ++t) {
    const std::uint32_t stamp = ++stamp_;
    // Vertex conflicts at t.
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t v = static_cast<std::size_t>(vertex_at(*paths[i], t));
      if (stamp_current_[v] == stamp) return false;
      stamp_current_[v] = stamp;
      owner_current_[v] = static_cast<int>(i);
    }
    // Swap conflicts between t - 1 and t: robot i goes a -> b while the robot that was on b
    // goes b -> a.
    if (t > 0) {
      for (std::size_t i = 0; i < n; ++i) {
        const int a = vertex_at(*paths[i], t - 1);
        const int b = vertex_at(*paths[i], t);
        if (a == b) continue;
        const std::size_t sb = static_cast<std::size_t>(b);
        if (stamp_previous_[sb] != stamp - 1) continue;
        const std::size_t j = static_cast<std::size_t>(owner_previous_[sb]);
        if (vertex_at(*paths[j], t) == a) return false;
      }
    }
    std::swap(owner_current_, owner_previous_);
    std::swap(stamp_current_, stamp_previous_);
  }
  return true;
}

Result<HungarianBaselineResult> solve_hungarian_baseline(const GridProblem& problem,
                                                         const HungarianBaselineOptions& options) {
  if (Result<bool> valid = validate(problem); !valid) return valid.error();
  if (options.max_assignments < 1) {
    return Error{"max_assignments must be >= 1, got " + std::to_string(options.max_assignments)};
  }
  if (options.lateral_moves != LateralMoves::kFirst &&
      options.lateral_moves != LateralMoves::kLast) {
    return Error{"lateral_moves is neither kFirst nor kLast"};
  }
  const int n = static_cast<int>(problem.robots.size());
  const std::size_t sn = static_cast<std::size_t>(n);

  // The paper's cost model for the assignment: cost(i, j) = free_path_cost(robot i, target j).
  CostMatrix costs(n);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      costs.set(i, j,
                free_path_cost(problem, problem.robots[static_cast<std::size_t>(i)],
                               problem.targets[static_cast<std::size_t>(j)]));
    }
  }
  Result<MurtyRanking> made = MurtyRanking::create(std::move(costs));
  if (!made)
    return Error{"the grid is too large for the assignment costs: " + made.error().message};
  MurtyRanking& ranking = made.value();

  GridAStarOptions astar_options;
  astar_options.lateral_moves = options.lateral_moves;
  GridAStar astar(problem, astar_options);
  PaddedPathChecker checker(problem.grid);
  // A* paths per (robot, target) pair, computed when an assignment first needs them.
  std::vector<std::vector<int>> path_cache(sn * sn);
  std::vector<char> cached(sn * sn, 0);
  std::vector<const std::vector<int>*> chosen(sn, nullptr);

  HungarianBaselineResult result;
  LinearAssignment assignment;
  while (result.assignments_tried < options.max_assignments) {
    if (!ranking.next(assignment)) {
      result.exhausted = true;
      break;
    }
    if (result.assignments_tried == 0) result.optimal_assignment_cost = assignment.cost;
    ++result.assignments_tried;
    for (std::size_t i = 0; i < sn; ++i) {
      const std::size_t target = static_cast<std::size_t>(assignment.col_of_row[i]);
      const std::size_t key = i * sn + target;
      if (!cached[key]) {
        astar.find_index_path(problem.grid.index(problem.robots[i]),
                              problem.grid.index(problem.targets[target]), path_cache[key]);
        cached[key] = 1;
      }
      chosen[i] = &path_cache[key];
    }
    if (!checker.conflict_free(chosen)) continue;

    // Conflict-free: pad every path to the makespan (the longest path).
    result.found = true;
    GridSolution& solution = result.solution;
    solution.assignment = assignment.col_of_row;
    std::size_t length = 0;
    for (const std::vector<int>* path : chosen) length = std::max(length, path->size());
    solution.makespan = static_cast<int>(length) - 1;
    solution.paths.assign(sn, {});
    for (std::size_t i = 0; i < sn; ++i) {
      solution.paths[i].reserve(length);
      for (std::size_t t = 0; t < length; ++t) {
        solution.paths[i].push_back(problem.grid.point(vertex_at(*chosen[i], t)));
      }
    }
    summarize(problem, solution);
    break;
  }
  result.cap_hit = !result.found && !result.exhausted;
  return result;
}

}  // namespace react::assignment
