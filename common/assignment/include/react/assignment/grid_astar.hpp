#pragma once

#include <cstdint>
#include <vector>

#include "react/assignment/grid_problem.hpp"
#include "react/core/result.hpp"

// A* on the full 4-neighbour grid with the paper's cost model (Sec. III: Delta x_max per lateral
// move, 1 per longitudinal move): the per-robot path planner of the Hungarian-based baseline
// (ref. cai2023formation). Other robots are ignored; conflicts are the caller's business.
namespace react::assignment {

// Where a cheapest path makes its lateral (column-changing) moves. On the open grid many paths
// are cheapest; this picks one deterministically.
enum class LateralMoves {
  kFirst,  // at the start's x, then drive longitudinally (plain A* tie-breaking)
  kLast,   // drive longitudinally first, then change column at the goal's x
};

struct GridAStarOptions {
  // Which of the cheapest paths to return (default: plain A* tie-breaking, kFirst).
  LateralMoves lateral_moves = LateralMoves::kFirst;
};

// A cheapest path: vertices from start to goal, consecutive ones 4-neighbours.
struct GridPath {
  std::vector<GridPoint> vertices;
  std::int64_t cost = 0;  // sum of move_cost along the path
};

// A* search with the admissible (on the open grid, exact) heuristic free_path_cost.
//
// Tie-breaking is deterministic: among open vertices with equal f = g + h the one with the larger
// g is expanded first, then the one with the smaller vertex index; a vertex keeps the first
// parent that reaches it with its final g. On the open grid with dx_max > 1 this yields the path
// that makes all its lateral (column-changing) moves first, at the start's x, and then drives
// longitudinally, and A* expands only that path's vertices. LateralMoves::kLast searches from the
// goal to the start with the same rule and reverses the result (costs are symmetric).
//
// The object keeps its workspace (arrays over the grid's vertices, allocated on first use) across
// searches; reuse one object for many searches on the same grid.
class GridAStar {
 public:
  // Searches on problem.grid with problem.dx_max (only these two are used; dx_max >= 1).
  explicit GridAStar(const GridProblem& problem, const GridAStarOptions& options = {});

  // Errors: start or goal outside the grid.
  Result<GridPath> find_path(GridPoint start, GridPoint goal);

  // The allocation-free form for hot loops: start and goal are vertex indices (GridGraph::index),
  // which must be valid; `path` receives the vertex indices from start to goal, reusing its
  // storage. Returns the path's cost.
  std::int64_t find_index_path(int start, int goal, std::vector<int>& path);

  // Vertices expanded by the last search.
  int expansions() const { return expansions_; }

 private:
  struct OpenEntry {
    std::int64_t f = 0;
    std::int64_t g = 0;
    int vertex = 0;
  };
  static bool worse(const OpenEntry& a, const OpenEntry& b);  // heap order: a expanded after b

  std::int64_t heuristic(int vertex, GridPoint goal) const;

  // The forward A* search from start to goal.
  std::int64_t search(int start, int goal, std::vector<int>& path);

  GridGraph grid_;
  std::int64_t dx_max_ = 1;
  GridAStarOptions options_;
  std::vector<std::int64_t> g_;
  std::vector<int> parent_;
  std::vector<std::uint32_t> seen_;    // == search_ when g_/parent_ are valid in this search
  std::vector<std::uint32_t> closed_;  // == search_ when expanded in this search
  std::uint32_t search_ = 0;
  std::vector<OpenEntry> open_;
  int expansions_ = 0;
};

}  // namespace react::assignment
