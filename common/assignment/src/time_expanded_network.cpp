#include "react/assignment/time_expanded_network.hpp"

#include <limits>

namespace react::assignment {
namespace {

constexpr int kUnreached = std::numeric_limits<int>::max() / 2;

// Breadth-first distances on the open 4-neighbour grid from every point in `sources`.
void grid_distances(const GridGraph& grid, const std::vector<GridPoint>& sources,
                    std::vector<int>& distance, std::vector<int>& queue) {
  distance.assign(static_cast<std::size_t>(grid.vertex_count()), kUnreached);
  queue.clear();
  for (const GridPoint& p : sources) {
    distance[static_cast<std::size_t>(grid.index(p))] = 0;
    queue.push_back(grid.index(p));
  }
  for (std::size_t head = 0; head < queue.size(); ++head) {
    const GridPoint p = grid.point(queue[head]);
    const int d = distance[static_cast<std::size_t>(queue[head])] + 1;
    const GridPoint neighbours[] = {{p.x + 1, p.y}, {p.x - 1, p.y}, {p.x, p.y + 1}, {p.x, p.y - 1}};
    for (const GridPoint& n : neighbours) {
      if (!grid.contains(n)) continue;
      int& dn = distance[static_cast<std::size_t>(grid.index(n))];
      if (dn > d) {
        dn = d;
        queue.push_back(grid.index(n));
      }
    }
  }
}

}  // namespace

// Node layout: source 0, sink 1, "0 out" of every vertex, then per step t the block
// ["t in" of every vertex, "t out" of every vertex, gadget ins, gadget outs].
int TimeExpandedNetwork::layer_size() const {
  return 2 * vertices_ + (expansion_ == EdgeExpansion::kPaperGadget ? 2 * edges_ : 0);
}

std::int64_t TimeExpandedNetwork::node_count(const GridProblem& problem, int horizon,
                                             EdgeExpansion expansion) {
  const std::int64_t width = problem.grid.width();
  const std::int64_t height = problem.grid.height();
  const std::int64_t vertices = width * height;
  const std::int64_t edges = (width - 1) * height + width * (height - 1);
  const std::int64_t layer =
      2 * vertices + (expansion == EdgeExpansion::kPaperGadget ? 2 * edges : 0);
  return 2 + vertices + std::int64_t{horizon} * layer;
}

int TimeExpandedNetwork::out_node(int t, int v) const {
  if (t == 0) return 2 + v;
  return 2 + vertices_ + (t - 1) * layer_size() + vertices_ + v;
}

int TimeExpandedNetwork::in_node(int t, int v) const {
  return 2 + vertices_ + (t - 1) * layer_size() + v;
}

void TimeExpandedNetwork::build(const GridProblem& problem, int horizon, EdgeExpansion expansion) {
  const GridGraph& grid = problem.grid;
  horizon_ = horizon;
  expansion_ = expansion;
  vertices_ = grid.vertex_count();
  edge_list_.clear();
  for (int y = 0; y < grid.height(); ++y) {
    for (int x = 0; x < grid.width(); ++x) {
      const int v = grid.index({x, y});
      if (x + 1 < grid.width()) edge_list_.emplace_back(v, grid.index({x + 1, y}));
      if (y + 1 < grid.height()) edge_list_.emplace_back(v, grid.index({x, y + 1}));
    }
  }
  edges_ = static_cast<int>(edge_list_.size());
  grid_distances(grid, problem.robots, distance_from_robots_, queue_);
  grid_distances(grid, problem.targets, distance_to_targets_, queue_);
  const auto usable = [&](int t, int v) {
    return distance_from_robots_[static_cast<std::size_t>(v)] <= t &&
           distance_to_targets_[static_cast<std::size_t>(v)] <= horizon - t;
  };

  network_.reset(static_cast<int>(node_count(problem, horizon, expansion)));
  for (const GridPoint& r : problem.robots) {
    if (usable(0, grid.index(r))) network_.add_arc(source(), out_node(0, grid.index(r)), 1, 0);
  }
  for (int t = 1; t <= horizon; ++t) {
    const int gadget_base = in_node(t, 0) + 2 * vertices_;
    for (int v = 0; v < vertices_; ++v) {
      if (!usable(t, v)) continue;
      if (usable(t - 1, v)) network_.add_arc(out_node(t - 1, v), in_node(t, v), 1, 0);
      network_.add_arc(in_node(t, v), out_node(t, v), 1, 0);
    }
    for (int e = 0; e < edges_; ++e) {
      const auto [a, b] = edge_list_[static_cast<std::size_t>(e)];
      const bool a_to_b = usable(t - 1, a) && usable(t, b);
      const bool b_to_a = usable(t - 1, b) && usable(t, a);
      if (!a_to_b && !b_to_a) continue;
      const FlowNetwork::Cost move = move_cost(problem, grid.point(a), grid.point(b));
      if (expansion == EdgeExpansion::kDirectArcs) {
        if (a_to_b) network_.add_arc(out_node(t - 1, a), in_node(t, b), 1, move);
        if (b_to_a) network_.add_arc(out_node(t - 1, b), in_node(t, a), 1, move);
        continue;
      }
      const int gadget_in = gadget_base + e;
      const int gadget_out = gadget_base + edges_ + e;
      if (a_to_b) {
        network_.add_arc(out_node(t - 1, a), gadget_in, 1, 0);
        network_.add_arc(gadget_out, in_node(t, b), 1, 0);
      }
      if (b_to_a) {
        network_.add_arc(out_node(t - 1, b), gadget_in, 1, 0);
        network_.add_arc(gadget_out, in_node(t, a), 1, 0);
      }
      network_.add_arc(gadget_in, gadget_out, 1, move);  // Delta x_max or 1
    }
  }
  for (const GridPoint& g : problem.targets) {
    if (usable(horizon, grid.index(g))) {
      network_.add_arc(out_node(horizon, grid.index(g)), sink(), 1, 0);
    }
  }
  network_.finalize();
}

void TimeExpandedNetwork::decode(const GridProblem& problem, GridSolution& solution) const {
  const GridGraph& grid = problem.grid;
  const std::size_t n = problem.robots.size();
  // The forward arc out of `node` that carries flow, or -1.
  const auto flowing_arc = [&](int node) {
    for (int a = network_.arcs_begin(node); a < network_.arcs_end(node); ++a) {
      if (network_.is_forward(a) && network_.flow(a) > 0) return a;
    }
    return -1;
  };
  solution.assignment.assign(n, -1);
  solution.paths.assign(n, {});
  solution.makespan = horizon_;
  for (std::size_t i = 0; i < n; ++i) {
    std::vector<GridPoint>& path = solution.paths[i];
    int v = grid.index(problem.robots[i]);
    path.push_back(problem.robots[i]);
    for (int t = 1; t <= horizon_; ++t) {
      int node = network_.head(flowing_arc(out_node(t - 1, v)));
      if (node >= in_node(t, 0) + 2 * vertices_) {  // entered an edge gadget: cross it
        node = network_.head(flowing_arc(node));    // gadget in -> gadget out
        node = network_.head(flowing_arc(node));    // gadget out -> "t in" of the other end
      }
      v = node - in_node(t, 0);
      path.push_back(grid.point(v));
    }
    for (std::size_t j = 0; j < n; ++j) {
      if (problem.targets[j] == path.back()) solution.assignment[i] = static_cast<int>(j);
    }
  }
  summarize(problem, solution);
}

}  // namespace react::assignment
