#include "react/assignment/tcf_r2t.hpp"

#include <algorithm>

namespace react::assignment {
int bottleneck_lower_bound(const GridProblem& problem) {
  // Raise the threshold through the distinct distances, starting where every robot and every
  // target has at least one partner, and keep the matching found so far: a matching within a
  // threshold stays one within a larger threshold, so only unmatched robots are augmented
  // (Kuhn's augmenting paths); a robot that cannot be matched yet is retried at each larger
  // threshold.
  const std::size_t n = problem.robots.size();
  if (n == 0 || problem.targets.size() != n) return 0;
  std::vector<int> distance(n * n);
  std::vector<int> distinct;
  distinct.reserve(n * n);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = 0; j < n; ++j) {
      distance[i * n + j] = manhattan(problem.robots[i], problem.targets[j]);
      distinct.push_back(distance[i * n + j]);
    }
  }
  int start = 0;
  for (std::size_t i = 0; i < n; ++i) {
    int nearest_target = distance[i * n];
    int nearest_robot = distance[i];
    for (std::size_t j = 1; j < n; ++j) {
      nearest_target = std::min(nearest_target, distance[i * n + j]);
      nearest_robot = std::min(nearest_robot, distance[j * n + i]);
    }
    start = std::max({start, nearest_target, nearest_robot});
  }
  std::sort(distinct.begin(), distinct.end());
  distinct.erase(std::unique(distinct.begin(), distinct.end()), distinct.end());

  std::vector<int> target_owner(n, -1);
  std::vector<int> robot_target(n, -1);
  std::vector<int> visited(n, -1);
  int limit = 0;
  int stamp = 0;
  const auto augment = [&](auto&& self, std::size_t robot) -> bool {
    for (std::size_t j = 0; j < n; ++j) {
      if (visited[j] == stamp || distance[robot * n + j] > limit) continue;
      visited[j] = stamp;
      if (target_owner[j] < 0 || self(self, static_cast<std::size_t>(target_owner[j]))) {
        target_owner[j] = static_cast<int>(robot);
        robot_target[robot] = static_cast<int>(j);
        return true;
      }
    }
    return false;
  };
  std::size_t matched = 0;
  for (int d : distinct) {
    if (d < start) continue;
    limit = d;
    for (std::size_t i = 0; i < n; ++i) {
      if (robot_target[i] >= 0) continue;
      ++stamp;
      if (augment(augment, i)) ++matched;
    }
    if (matched == n) return d;
  }
  return distinct.back();  // not reached: the largest distance admits a perfect matching
}

namespace {

// The most nodes a time-expanded network may have (about 1 GiB of arcs at the worst).
constexpr std::int64_t kMaxNetworkNodes = std::int64_t{1} << 24;

}  // namespace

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
  // A horizon whose network would exceed kMaxNetworkNodes is not built; it counts as
  // infeasible and, if the search ends there, the solve fails with the reason.
  bool too_large = false;
  const auto fits = [&](int horizon) {
    const bool ok =
        TimeExpandedNetwork::node_count(problem, horizon, options_.expansion) <= kMaxNetworkNodes;
    too_large = too_large || !ok;
    return ok;
  };
  stats.lower_bound = options_.bottleneck_lower_bound ? bottleneck_lower_bound(problem) : 0;

  // Paper Algorithm 1 runs the min-cost max-flow at every horizon; its flow tells whether the
  // horizon is feasible. The doubling search runs it at the lower bound (usually the answer)
  // and only a max-flow at the other horizons it tries.
  const auto min_cost_flow_at = [&](int horizon) {
    ++stats.horizons_tried;
    if (!fits(horizon)) return MinCostFlow::Outcome{};
    network_.build(problem, horizon, options_.expansion);
    return min_cost_flow_.solve(network_.flow_network(), network_.source(), network_.sink(), n);
  };
  const auto check = [&](int horizon) {
    ++stats.horizons_tried;
    return fits(horizon) && feasible(problem, horizon);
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
  if (outcome.flow < n && too_large) {
    return Error{
        "the time-expanded network would exceed 2^24 nodes before a feasible horizon: "
        "the grid is too large for TCF-R2T"};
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
