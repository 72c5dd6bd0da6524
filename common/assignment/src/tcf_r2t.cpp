#include "react/assignment/tcf_r2t.hpp"

#include <algorithm>

namespace react::assignment {
namespace {

// Kuhn's augmenting paths: is there a perfect matching using pairs at distance <= limit?
bool perfect_matching_within(const GridProblem& problem, int limit) {
  const std::size_t n = problem.robots.size();
  std::vector<int> target_owner(n, -1);
  std::vector<char> visited(n);
  const auto augment = [&](auto&& self, std::size_t robot) -> bool {
    for (std::size_t j = 0; j < n; ++j) {
      if (visited[j] || manhattan(problem.robots[robot], problem.targets[j]) > limit) continue;
      visited[j] = 1;
      if (target_owner[j] < 0 || self(self, static_cast<std::size_t>(target_owner[j]))) {
        target_owner[j] = static_cast<int>(robot);
        return true;
      }
    }
    return false;
  };
  for (std::size_t i = 0; i < n; ++i) {
    std::fill(visited.begin(), visited.end(), 0);
    if (!augment(augment, i)) return false;
  }
  return true;
}

}  // namespace

int bottleneck_lower_bound(const GridProblem& problem) {
  std::vector<int> distances;
  distances.reserve(problem.robots.size() * problem.targets.size());
  for (const GridPoint& r : problem.robots) {
    for (const GridPoint& g : problem.targets) distances.push_back(manhattan(r, g));
  }
  std::sort(distances.begin(), distances.end());
  distances.erase(std::unique(distances.begin(), distances.end()), distances.end());
  std::size_t lo = 0;
  std::size_t hi = distances.size() - 1;  // the largest distance always admits a matching
  while (lo < hi) {
    const std::size_t mid = (lo + hi) / 2;
    if (perfect_matching_within(problem, distances[mid])) {
      hi = mid;
    } else {
      lo = mid + 1;
    }
  }
  return distances[lo];
}

bool TcfR2tSolver::feasible(const GridProblem& problem, int horizon) {
  network_.build(problem, horizon, options_.expansion);
  const int n = static_cast<int>(problem.robots.size());
  return max_flow_.solve(network_.flow_network(), network_.source(), network_.sink(), n) == n;
}

Result<TcfR2tResult> TcfR2tSolver::solve(const GridProblem& problem) {
  if (Result<bool> valid = validate(problem); !valid) return valid.error();
  const int n = static_cast<int>(problem.robots.size());
  TcfR2tResult result;
  TcfR2tStatistics& stats = result.statistics;

  // Yu & LaValle's bound (paper Sec. III): the optimal makespan is below N + l, l the largest
  // distance between a robot and a target.
  int largest = 0;
  for (const GridPoint& r : problem.robots) {
    for (const GridPoint& g : problem.targets) largest = std::max(largest, manhattan(r, g));
  }
  const int upper = n + largest;
  stats.lower_bound = options_.bottleneck_lower_bound ? bottleneck_lower_bound(problem) : 0;

  // Paper Algorithm 1 runs the min-cost max-flow at every horizon; its flow tells whether the
  // horizon is feasible. The doubling search runs it at the lower bound (usually the answer)
  // and only a max-flow at the other horizons it tries.
  const auto min_cost_flow_at = [&](int horizon) {
    ++stats.horizons_tried;
    network_.build(problem, horizon, options_.expansion);
    return min_cost_flow_.solve(network_.flow_network(), network_.source(), network_.sink(), n);
  };
  const auto check = [&](int horizon) {
    ++stats.horizons_tried;
    return feasible(problem, horizon);
  };
  int horizon = stats.lower_bound;
  MinCostFlow::Outcome outcome = min_cost_flow_at(horizon);
  if (outcome.flow < n && options_.search == HorizonSearch::kLinear) {
    while (horizon < upper && outcome.flow < n) outcome = min_cost_flow_at(++horizon);
  } else if (outcome.flow < n) {
    // Feasibility is monotone in T (robots can wait on their targets): grow the step until a
    // feasible horizon, then bisect between the last infeasible one and it.
    int infeasible = horizon;
    int step = 1;
    int candidate = std::min(horizon + 1, upper);
    while (candidate > infeasible && !check(candidate)) {
      infeasible = candidate;
      step *= 2;
      candidate = std::min(infeasible + step, upper);
    }
    if (candidate <= infeasible) candidate = upper + 1;  // even `upper` is infeasible
    while (candidate - infeasible > 1 && candidate <= upper) {
      const int mid = infeasible + (candidate - infeasible) / 2;
      if (check(mid)) {
        candidate = mid;
      } else {
        infeasible = mid;
      }
    }
    horizon = candidate;
    if (horizon <= upper) outcome = min_cost_flow_at(horizon);
  }
  if (outcome.flow < n) {
    return Error{"no conflict-free plan within " + std::to_string(upper) +
                 " steps (N + largest distance): the grid is too small for the robots"};
  }
  stats.mcmf_phases = outcome.phases;
  stats.network_nodes = network_.flow_network().node_count();
  stats.network_arcs = network_.flow_network().arc_count() / 2;
  network_.decode(problem, result.solution);
  if (result.solution.cost != outcome.cost) {
    return Error{"internal: decoded paths cost " + std::to_string(result.solution.cost) +
                 ", the flow " + std::to_string(outcome.cost)};
  }
  return result;
}

std::vector<std::vector<Eigen::Vector2d>> metric_paths(const GridFrame& frame,
                                                       const GridSolution& solution) {
  std::vector<std::vector<Eigen::Vector2d>> paths;
  paths.reserve(solution.paths.size());
  for (const std::vector<GridPoint>& path : solution.paths) {
    std::vector<Eigen::Vector2d>& metric = paths.emplace_back();
    metric.reserve(path.size());
    for (const GridPoint& p : path) metric.push_back(frame.to_metric(p));
  }
  return paths;
}

}  // namespace react::assignment
