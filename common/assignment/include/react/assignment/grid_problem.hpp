#pragma once

#include <Eigen/Core>
#include <compare>
#include <cstdint>
#include <string>
#include <vector>

#include "react/core/result.hpp"

// The robot-to-target assignment problem on a grid (paper Sec. III, Fig. TCF-R2T(a)-(b)):
// robots R and targets G aligned longitudinally, rounded to a 4-neighbour grid with linear
// indexing, and the cost model shared by TCF-R2T and the Hungarian-based baseline.
namespace react::assignment {

// A grid vertex: x longitudinal (forward), y lateral (the column).
struct GridPoint {
  int x = 0;
  int y = 0;

  auto operator<=>(const GridPoint&) const = default;
};

// "(x, y)", for messages.
std::string to_string(GridPoint p);

// The full width x height 4-neighbour rectangle. Vertex index = x + y * width, which is the
// paper's linear indexing index = x + y (max(x) + 1); point() is its inverse.
class GridGraph {
 public:
  GridGraph() = default;
  GridGraph(int width, int height) : width_(width), height_(height) {}

  int width() const { return width_; }
  int height() const { return height_; }
  int vertex_count() const { return width_ * height_; }
  int index(GridPoint p) const { return p.x + p.y * width_; }
  GridPoint point(int index) const { return {index % width_, index / width_}; }
  bool contains(GridPoint p) const { return p.x >= 0 && p.y >= 0 && p.x < width_ && p.y < height_; }
  // Whether a and b are 4-neighbours.
  static bool adjacent(GridPoint a, GridPoint b) {
    const int dx = a.x > b.x ? a.x - b.x : b.x - a.x;
    const int dy = a.y > b.y ? a.y - b.y : b.y - a.y;
    return dx + dy == 1;
  }

 private:
  int width_ = 0;
  int height_ = 0;
};

struct GridProblem {
  GridGraph grid;
  std::vector<GridPoint> robots;   // start cells, pairwise distinct
  std::vector<GridPoint> targets;  // target cells, pairwise distinct, as many as robots
  // Cost of a move that changes column (a lateral move): Delta x_max, the maximum possible
  // longitudinal travel distance (grid width - 1, at least 1).
  std::int64_t dx_max = 1;
};

// The cost model of the paper (Sec. III): Delta x_max for a move that changes column, 1 for a
// move without column change, 0 for waiting. `from` and `to` are equal or 4-neighbours.
inline std::int64_t move_cost(const GridProblem& problem, GridPoint from, GridPoint to) {
  if (from == to) return 0;
  return from.y != to.y ? problem.dx_max : 1;
}

// Cost of going from `from` to `to` along a shortest path of the cost model, ignoring others:
// every lateral step costs dx_max, every longitudinal step 1.
inline std::int64_t free_path_cost(const GridProblem& problem, GridPoint from, GridPoint to) {
  const int dx = from.x > to.x ? from.x - to.x : to.x - from.x;
  const int dy = from.y > to.y ? from.y - to.y : to.y - from.y;
  return problem.dx_max * dy + dx;
}

inline int manhattan(GridPoint a, GridPoint b) {
  return (a.x > b.x ? a.x - b.x : b.x - a.x) + (a.y > b.y ? a.y - b.y : b.y - a.y);
}

// A solution: robot i goes to target assignment[i] along paths[i], one vertex per time step,
// all paths makespan + 1 long (robots that arrive early wait on their target).
struct GridSolution {
  std::vector<int> assignment;
  std::vector<std::vector<GridPoint>> paths;
  int makespan = 0;
  std::int64_t cost = 0;   // sum of move_cost over all paths
  int column_changes = 0;  // number of lateral moves over all paths
};

// Recomputes cost and column_changes of `solution` from its paths.
void summarize(const GridProblem& problem, GridSolution& solution);

// How metric positions became grid points, to map grid paths back.
struct GridFrame {
  Eigen::Vector2d origin = Eigen::Vector2d::Zero();  // metric position of grid point (0, 0)
  double cell_x = 1.0;                               // [m] per grid step along x
  double cell_y = 1.0;                               // [m] per grid step along y
  double target_shift_x = 0.0;  // [m] added to the targets' x by the longitudinal alignment

  Eigen::Vector2d to_metric(GridPoint p) const {
    return origin + Eigen::Vector2d(cell_x * p.x, cell_y * p.y);
  }
};

struct GridOptions {
  double cell_x = 1.0;  // [m] grid step along x (longitudinal); > 0
  double cell_y = 1.0;  // [m] grid step along y (lateral); > 0
  int margin = 0;       // free grid cells added around the bounding box on every side; >= 0
};

struct GridInstance {
  GridProblem problem;
  GridFrame frame;
};

// Paper Fig. TCF-R2T(a)-(b): shifts the targets along x so that their minimum x equals the
// robots' (translation preserves the optimal assignment), rounds every position to the grid,
// and builds the bounding rectangle (plus margin). Errors: empty input, different numbers of
// robots and targets, non-finite coordinates, bad options, two robots or two targets in one
// cell after rounding, a grid too large (more than 2^22 vertices).
Result<GridInstance> make_grid_problem(const std::vector<Eigen::Vector2d>& robots,
                                       const std::vector<Eigen::Vector2d>& targets,
                                       const GridOptions& options);

// Checks a problem given directly in grid coordinates (what make_grid_problem guarantees):
// same non-zero counts, all points inside the grid, distinct starts, distinct targets,
// dx_max >= 1.
Result<bool> validate(const GridProblem& problem);

}  // namespace react::assignment
