#include "react/assignment/grid_problem.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <string>

namespace react::assignment {
namespace {

constexpr long kMaxGridVertices = 1L << 22;

}  // namespace

std::string to_string(GridPoint p) {
  return "(" + std::to_string(p.x) + ", " + std::to_string(p.y) + ")";
}

void summarize(const GridProblem& problem, GridSolution& solution) {
  solution.cost = 0;
  solution.column_changes = 0;
  for (const std::vector<GridPoint>& path : solution.paths) {
    for (std::size_t t = 1; t < path.size(); ++t) {
      solution.cost += move_cost(problem, path[t - 1], path[t]);
      if (path[t - 1].y != path[t].y) ++solution.column_changes;
    }
  }
}

Result<GridInstance> make_grid_problem(const std::vector<Eigen::Vector2d>& robots,
                                       const std::vector<Eigen::Vector2d>& targets,
                                       const GridOptions& options) {
  if (robots.empty()) return Error{"no robots"};
  if (robots.size() != targets.size()) {
    return Error{std::to_string(robots.size()) + " robots but " + std::to_string(targets.size()) +
                 " targets"};
  }
  if (!(options.cell_x > 0.0) || !(options.cell_y > 0.0) || !std::isfinite(options.cell_x) ||
      !std::isfinite(options.cell_y)) {
    return Error{"grid cell sizes must be finite and > 0"};
  }
  if (options.margin < 0) return Error{"grid margin must be >= 0"};
  for (std::size_t i = 0; i < robots.size(); ++i) {
    if (!robots[i].allFinite()) return Error{"robot " + std::to_string(i) + " is not finite"};
    if (!targets[i].allFinite()) return Error{"target " + std::to_string(i) + " is not finite"};
  }

  // Longitudinal alignment: the targets' minimum x moves onto the robots' minimum x.
  double robots_min_x = robots[0].x();
  double targets_min_x = targets[0].x();
  for (std::size_t i = 1; i < robots.size(); ++i) {
    robots_min_x = std::min(robots_min_x, robots[i].x());
    targets_min_x = std::min(targets_min_x, targets[i].x());
  }
  const double shift_x = robots_min_x - targets_min_x;
  std::vector<Eigen::Vector2d> shifted = targets;
  for (Eigen::Vector2d& t : shifted) t.x() += shift_x;

  double min_x = robots_min_x;
  double min_y = robots[0].y();
  for (std::size_t i = 0; i < robots.size(); ++i) {
    min_y = std::min({min_y, robots[i].y(), shifted[i].y()});
  }
  GridFrame frame;
  frame.cell_x = options.cell_x;
  frame.cell_y = options.cell_y;
  frame.target_shift_x = shift_x;
  frame.origin = Eigen::Vector2d(min_x - options.margin * options.cell_x,
                                 min_y - options.margin * options.cell_y);

  GridInstance instance;
  auto to_grid = [&](const Eigen::Vector2d& p) {
    return GridPoint{static_cast<int>(std::lround((p.x() - frame.origin.x()) / options.cell_x)),
                     static_cast<int>(std::lround((p.y() - frame.origin.y()) / options.cell_y))};
  };
  int max_x = 0;
  int max_y = 0;
  const double limit = static_cast<double>(kMaxGridVertices);
  for (std::size_t i = 0; i < robots.size(); ++i) {
    const Eigen::Vector2d r =
        (robots[i] - frame.origin).cwiseQuotient(Eigen::Vector2d(options.cell_x, options.cell_y));
    const Eigen::Vector2d g =
        (shifted[i] - frame.origin).cwiseQuotient(Eigen::Vector2d(options.cell_x, options.cell_y));
    if (r.maxCoeff() > limit || g.maxCoeff() > limit) {
      return Error{"the positions span more than 2^22 grid cells: choose larger cells"};
    }
    instance.problem.robots.push_back(to_grid(robots[i]));
    instance.problem.targets.push_back(to_grid(shifted[i]));
    max_x = std::max({max_x, instance.problem.robots.back().x, instance.problem.targets.back().x});
    max_y = std::max({max_y, instance.problem.robots.back().y, instance.problem.targets.back().y});
  }
  const long width = max_x + 1L + options.margin;
  const long height = max_y + 1L + options.margin;
  if (width * height > kMaxGridVertices) {
    return Error{"the grid would have " + std::to_string(width * height) +
                 " vertices, more than 2^22: choose larger cells"};
  }
  instance.problem.grid = GridGraph(static_cast<int>(width), static_cast<int>(height));
  instance.problem.dx_max = std::max<std::int64_t>(1, width - 1);
  instance.frame = frame;
  if (Result<bool> valid = validate(instance.problem); !valid) return valid.error();
  return instance;
}

Result<bool> validate(const GridProblem& problem) {
  if (problem.robots.empty()) return Error{"no robots"};
  if (problem.robots.size() != problem.targets.size()) {
    return Error{std::to_string(problem.robots.size()) + " robots but " +
                 std::to_string(problem.targets.size()) + " targets"};
  }
  if (problem.grid.width() <= 0 || problem.grid.height() <= 0) return Error{"empty grid"};
  if (static_cast<long>(problem.grid.width()) * problem.grid.height() > kMaxGridVertices) {
    return Error{"the grid has more than 2^22 vertices"};
  }
  if (problem.dx_max < 1) return Error{"dx_max must be >= 1"};
  if (problem.dx_max > kMaxGridVertices) return Error{"dx_max must be <= 2^22"};
  std::set<GridPoint> starts;
  std::set<GridPoint> goals;
  for (std::size_t i = 0; i < problem.robots.size(); ++i) {
    const GridPoint r = problem.robots[i];
    const GridPoint g = problem.targets[i];
    if (!problem.grid.contains(r)) {
      return Error{"robot " + std::to_string(i) + " at " + to_string(r) + " is outside the grid"};
    }
    if (!problem.grid.contains(g)) {
      return Error{"target " + std::to_string(i) + " at " + to_string(g) + " is outside the grid"};
    }
    if (!starts.insert(r).second) {
      return Error{"robot " + std::to_string(i) + " shares cell " + to_string(r) +
                   " with another robot after rounding"};
    }
    if (!goals.insert(g).second) {
      return Error{"target " + std::to_string(i) + " shares cell " + to_string(g) +
                   " with another target after rounding"};
    }
  }
  return true;
}

}  // namespace react::assignment
