#include "exhaustive.hpp"

#include <algorithm>
#include <map>
#include <string>
#include <vector>

namespace react::assignment::testing {
namespace {

// A joint configuration: robot i on vertex digit i of a base-V number.
using Key = std::int64_t;

struct Entry {
  std::int64_t cost = 0;
  Key parent = -1;
};

using Layer = std::map<Key, Entry>;

Key encode(const std::vector<int>& vertices, int base) {
  Key key = 0;
  for (std::size_t i = vertices.size(); i-- > 0;) key = key * base + vertices[i];
  return key;
}

std::vector<int> decode(Key key, int base, std::size_t robots) {
  std::vector<int> vertices(robots);
  for (std::size_t i = 0; i < robots; ++i) {
    vertices[i] = static_cast<int>(key % base);
    key /= base;
  }
  return vertices;
}

// Enumerates every conflict-free joint move from `current`, robot by robot.
class Expander {
 public:
  Expander(const GridProblem& problem, const std::vector<int>& current, std::int64_t cost,
           Key parent, Layer& next)
      : problem_(problem),
        current_(current),
        cost_(cost),
        parent_(parent),
        next_layer_(next),
        chosen_(current.size()) {}

  void run() { choose(0, 0); }

 private:
  void choose(std::size_t robot, std::int64_t step_cost) {
    const GridGraph& grid = problem_.grid;
    if (robot == current_.size()) {
      const Key key = encode(chosen_, grid.vertex_count());
      const std::int64_t total = cost_ + step_cost;
      auto [it, inserted] = next_layer_.emplace(key, Entry{total, parent_});
      if (!inserted && total < it->second.cost) it->second = Entry{total, parent_};
      return;
    }
    const GridPoint from = grid.point(current_[robot]);
    const GridPoint options[5] = {from,
                                  {from.x + 1, from.y},
                                  {from.x - 1, from.y},
                                  {from.x, from.y + 1},
                                  {from.x, from.y - 1}};
    for (const GridPoint to : options) {
      if (!grid.contains(to)) continue;
      const int v = grid.index(to);
      bool conflict = false;
      for (std::size_t j = 0; j < robot && !conflict; ++j) {
        const bool vertex_conflict = chosen_[j] == v;
        const bool swap_conflict = chosen_[j] == current_[robot] && v == current_[j];
        conflict = vertex_conflict || swap_conflict;
      }
      if (conflict) continue;
      chosen_[robot] = v;
      choose(robot + 1, step_cost + move_cost(problem_, from, to));
    }
  }

  const GridProblem& problem_;
  const std::vector<int>& current_;
  std::int64_t cost_;
  Key parent_;
  Layer& next_layer_;
  std::vector<int> chosen_;
};

}  // namespace

Result<ExhaustiveResult> solve_exhaustive(const GridProblem& problem, int horizon,
                                          const ExhaustiveLimits& limits) {
  if (Result<bool> valid = validate(problem); !valid) return valid.error();
  if (horizon < 0) return Error{"horizon must be >= 0"};
  const std::size_t n = problem.robots.size();
  const int base = problem.grid.vertex_count();
  if (static_cast<int>(n) > limits.max_robots || base > limits.max_vertices ||
      horizon > limits.max_horizon) {
    return Error{"instance too large for the exhaustive solver: " + std::to_string(n) +
                 " robots, " + std::to_string(base) + " vertices, horizon " +
                 std::to_string(horizon)};
  }

  std::vector<int> starts;
  for (GridPoint r : problem.robots) starts.push_back(problem.grid.index(r));
  std::vector<int> goals;
  for (GridPoint g : problem.targets) goals.push_back(problem.grid.index(g));
  std::sort(goals.begin(), goals.end());

  std::vector<Layer> layers(static_cast<std::size_t>(horizon) + 1);
  layers[0].emplace(encode(starts, base), Entry{0, -1});
  for (std::size_t t = 0; t < static_cast<std::size_t>(horizon); ++t) {
    for (const auto& [key, entry] : layers[t]) {
      const std::vector<int> current = decode(key, base, n);
      Expander(problem, current, entry.cost, key, layers[t + 1]).run();
    }
  }

  ExhaustiveResult result;
  for (const Layer& layer : layers) result.states += static_cast<std::int64_t>(layer.size());
  Key best = -1;
  for (const auto& [key, entry] : layers.back()) {
    std::vector<int> cells = decode(key, base, n);
    std::sort(cells.begin(), cells.end());
    if (cells != goals) continue;
    if (best < 0 || entry.cost < result.cost) {
      best = key;
      result.cost = entry.cost;
    }
  }
  if (best < 0) return result;

  result.feasible = true;
  GridSolution& plan = result.plan;
  plan.makespan = horizon;
  plan.paths.assign(n, std::vector<GridPoint>(static_cast<std::size_t>(horizon) + 1));
  Key key = best;
  for (std::size_t t = static_cast<std::size_t>(horizon) + 1; t-- > 0;) {
    const std::vector<int> cells = decode(key, base, n);
    for (std::size_t i = 0; i < n; ++i) plan.paths[i][t] = problem.grid.point(cells[i]);
    key = layers[t].at(key).parent;
  }
  plan.assignment.assign(n, -1);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = 0; j < n; ++j) {
      if (problem.targets[j] == plan.paths[i].back()) plan.assignment[i] = static_cast<int>(j);
    }
  }
  summarize(problem, plan);
  return result;
}

}  // namespace react::assignment::testing
