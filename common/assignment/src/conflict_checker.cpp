#include "react/assignment/conflict_checker.hpp"

#include <map>
#include <string>

namespace react::assignment {
namespace {

std::string at(GridPoint p) { return to_string(p); }

}  // namespace

ConflictReport check_solution(const GridProblem& problem, const GridSolution& solution) {
  ConflictReport report;
  auto fail = [&report](std::string problem_text) {
    report.problems.push_back(std::move(problem_text));
  };
  const std::size_t n = problem.robots.size();
  if (solution.assignment.size() != n || solution.paths.size() != n) {
    fail("expected " + std::to_string(n) + " assignments and paths, got " +
         std::to_string(solution.assignment.size()) + " and " +
         std::to_string(solution.paths.size()));
    return report;
  }
  if (solution.makespan < 0) {
    fail("makespan " + std::to_string(solution.makespan) + " is negative");
    return report;
  }
  std::vector<bool> target_used(n, false);
  for (std::size_t i = 0; i < n; ++i) {
    const int target = solution.assignment[i];
    if (target < 0 || static_cast<std::size_t>(target) >= n) {
      fail("robot " + std::to_string(i) + " is assigned to target " + std::to_string(target) +
           ", which does not exist");
      return report;
    }
    if (target_used[static_cast<std::size_t>(target)]) {
      fail("target " + std::to_string(target) + " is assigned twice");
    }
    target_used[static_cast<std::size_t>(target)] = true;
  }
  const std::size_t length = static_cast<std::size_t>(solution.makespan) + 1;
  for (std::size_t i = 0; i < n; ++i) {
    const std::vector<GridPoint>& path = solution.paths[i];
    const std::string robot = "robot " + std::to_string(i);
    if (path.size() != length) {
      fail(robot + ": path has " + std::to_string(path.size()) + " vertices, makespan " +
           std::to_string(solution.makespan) + " needs " + std::to_string(length));
      return report;
    }
    if (path.front() != problem.robots[i]) {
      fail(robot + ": path starts at " + at(path.front()) + ", the robot is at " +
           at(problem.robots[i]));
    }
    const GridPoint goal = problem.targets[static_cast<std::size_t>(solution.assignment[i])];
    if (path.back() != goal) {
      fail(robot + ": path ends at " + at(path.back()) + ", its target is at " + at(goal));
    }
    for (std::size_t t = 0; t < length; ++t) {
      if (!problem.grid.contains(path[t])) {
        fail(robot + ": " + at(path[t]) + " at t = " + std::to_string(t) + " is off the grid");
      }
      if (t > 0 && path[t] != path[t - 1] && !GridGraph::adjacent(path[t - 1], path[t])) {
        fail(robot + ": jumps from " + at(path[t - 1]) + " to " + at(path[t]) +
             " at t = " + std::to_string(t));
      }
    }
  }
  if (!report.ok()) return report;

  for (std::size_t t = 0; t < length; ++t) {
    std::map<GridPoint, std::size_t> occupant;
    for (std::size_t i = 0; i < n; ++i) {
      auto [it, inserted] = occupant.emplace(solution.paths[i][t], i);
      if (!inserted) {
        ++report.vertex_conflicts;
        fail("robots " + std::to_string(it->second) + " and " + std::to_string(i) + " share " +
             at(solution.paths[i][t]) + " at t = " + std::to_string(t));
      }
    }
    if (t == 0) continue;
    // A swap: robot i goes a -> b while robot j goes b -> a.
    std::map<std::pair<GridPoint, GridPoint>, std::size_t> moves;
    for (std::size_t i = 0; i < n; ++i) {
      const GridPoint from = solution.paths[i][t - 1];
      const GridPoint to = solution.paths[i][t];
      if (from == to) continue;
      moves.emplace(std::make_pair(from, to), i);
    }
    for (const auto& [move, i] : moves) {
      auto reverse = moves.find({move.second, move.first});
      if (reverse != moves.end() && i < reverse->second) {
        ++report.swap_conflicts;
        fail("robots " + std::to_string(i) + " and " + std::to_string(reverse->second) +
             " swap along " + at(move.first) + " - " + at(move.second) +
             " between t = " + std::to_string(t - 1) + " and " + std::to_string(t));
      }
    }
  }

  GridSolution recomputed = solution;
  summarize(problem, recomputed);
  if (recomputed.cost != solution.cost) {
    fail("reported cost " + std::to_string(solution.cost) + ", the paths cost " +
         std::to_string(recomputed.cost));
  }
  if (recomputed.column_changes != solution.column_changes) {
    fail("reported " + std::to_string(solution.column_changes) +
         " column changes, the paths have " + std::to_string(recomputed.column_changes));
  }
  return report;
}

}  // namespace react::assignment
