#include "react/assignment/grid_astar.hpp"

#include <algorithm>
#include <string>

namespace react::assignment {

GridAStar::GridAStar(const GridProblem& problem, const GridAStarOptions& options)
    : grid_(problem.grid), dx_max_(problem.dx_max < 1 ? 1 : problem.dx_max), options_(options) {}

bool GridAStar::worse(const OpenEntry& a, const OpenEntry& b) {
  if (a.f != b.f) return a.f > b.f;
  if (a.g != b.g) return a.g < b.g;
  return a.vertex > b.vertex;
}

std::int64_t GridAStar::heuristic(int vertex, GridPoint goal) const {
  const GridPoint p = grid_.point(vertex);
  const int dx = p.x > goal.x ? p.x - goal.x : goal.x - p.x;
  const int dy = p.y > goal.y ? p.y - goal.y : goal.y - p.y;
  return dx_max_ * dy + dx;  // free_path_cost
}

Result<GridPath> GridAStar::find_path(GridPoint start, GridPoint goal) {
  if (!grid_.contains(start)) return Error{"start " + to_string(start) + " is outside the grid"};
  if (!grid_.contains(goal)) return Error{"goal " + to_string(goal) + " is outside the grid"};
  std::vector<int> indices;
  GridPath path;
  path.cost = find_index_path(grid_.index(start), grid_.index(goal), indices);
  path.vertices.reserve(indices.size());
  for (int v : indices) path.vertices.push_back(grid_.point(v));
  return path;
}

std::int64_t GridAStar::find_index_path(int start, int goal, std::vector<int>& path) {
  if (options_.lateral_moves == LateralMoves::kFirst) return search(start, goal, path);
  const std::int64_t cost = search(goal, start, path);
  std::reverse(path.begin(), path.end());
  return cost;
}

std::int64_t GridAStar::search(int start, int goal, std::vector<int>& path) {
  const std::size_t vertices = static_cast<std::size_t>(grid_.vertex_count());
  if (g_.size() != vertices) {
    g_.assign(vertices, 0);
    parent_.assign(vertices, -1);
    seen_.assign(vertices, 0);
    closed_.assign(vertices, 0);
    search_ = 0;
  }
  if (++search_ == 0) {  // the stamp wrapped around: clear the stamps once
    std::fill(seen_.begin(), seen_.end(), 0);
    std::fill(closed_.begin(), closed_.end(), 0);
    search_ = 1;
  }
  const GridPoint goal_point = grid_.point(goal);
  const auto heap_order = [](const OpenEntry& a, const OpenEntry& b) { return worse(a, b); };
  open_.clear();
  expansions_ = 0;

  const std::size_t s = static_cast<std::size_t>(start);
  g_[s] = 0;
  parent_[s] = -1;
  seen_[s] = search_;
  open_.push_back({heuristic(start, goal_point), 0, start});
  while (!open_.empty()) {
    std::pop_heap(open_.begin(), open_.end(), heap_order);
    const OpenEntry entry = open_.back();
    open_.pop_back();
    const std::size_t u = static_cast<std::size_t>(entry.vertex);
    if (closed_[u] == search_ || entry.g != g_[u]) continue;  // stale entry
    closed_[u] = search_;
    ++expansions_;
    if (entry.vertex == goal) break;
    const GridPoint p = grid_.point(entry.vertex);
    // Neighbours: +x, -x (longitudinal, cost 1), +y, -y (lateral, cost dx_max).
    const GridPoint neighbours[4] = {
        {p.x + 1, p.y}, {p.x - 1, p.y}, {p.x, p.y + 1}, {p.x, p.y - 1}};
    for (int k = 0; k < 4; ++k) {
      const GridPoint q = neighbours[k];
      if (!grid_.contains(q)) continue;
      const int w = grid_.index(q);
      const std::size_t sw = static_cast<std::size_t>(w);
      if (closed_[sw] == search_) continue;
      const std::int64_t g = entry.g + (k < 2 ? 1 : dx_max_);
      if (seen_[sw] == search_ && g >= g_[sw]) continue;
      seen_[sw] = search_;
      g_[sw] = g;
      parent_[sw] = entry.vertex;
      open_.push_back({g + heuristic(w, goal_point), g, w});
      std::push_heap(open_.begin(), open_.end(), heap_order);
    }
  }

  // The open grid is connected, so the goal is always reached.
  path.clear();
  for (int v = goal; v >= 0; v = parent_[static_cast<std::size_t>(v)]) path.push_back(v);
  std::reverse(path.begin(), path.end());
  return g_[static_cast<std::size_t>(goal)];
}

}  // namespace react::assignment
