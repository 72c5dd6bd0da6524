#pragma once

#include <Eigen/Core>
#include <span>
#include <utility>
#include <vector>

// The guide path of RobotPlanner's third initial guess (DESIGN.md: "seed from a collision-free
// path"): a grid search round obstacle points, each grown by a clearance radius, from the robot
// to its goal when the straight line between them is blocked. A* on an 8-connected grid of cells
// in a box round the two ends, then string pulling (each kept vertex joined straight to the
// farthest later one in free line of sight), which removes the grid's zig-zag.
//
// Pure and deterministic: the same input gives the same path. Not thread-safe (one object per
// planner); the buffers are kept from search to search, so a search allocates nothing once they
// have grown to the largest box searched.
namespace react::planning {

struct GuidePathOptions {
  double cell = 0.1;    // the search grid's cell [m], finite, > 0
  double margin = 1.0;  // how far the box extends beyond `from` and `to` on each side [m], >= 0
  // The radius each point is grown by [m], finite (RobotPlanner passes d_thr_obs). A cell is
  // blocked when its centre is closer than this to a point.
  double clearance = 0.30;
  int max_cells_per_side = 400;  // a larger box is not searched, in [2, 10000]
};

// True if the segment from `a` to `b` passes closer than `radius` to one of `points`
// (non-finite points are ignored).
bool segment_near_points(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                         std::span<const Eigen::Vector2d> points, double radius);

// Resamples the polyline `path` (at least one vertex) evenly in arc length: with
// M = interior.cols() + 1, column k - 1 of `interior` becomes the point at arc length
// k / M * length(path), k = 1 .. M - 1 (the end points themselves are not written).
void resample_polyline(std::span<const Eigen::Vector2d> path,
                       Eigen::Ref<Eigen::Matrix2Xd> interior);

class GuidePathSearch {
 public:
  // Throws std::invalid_argument on bad options.
  explicit GuidePathSearch(const GuidePathOptions& options = {});

  // The guide path from `from` to `to` round `points` (non-finite ones ignored) into `path`:
  // the string-pulled polyline, path.front() == from and path.back() == to exactly, the inner
  // vertices cell centres. False, with `path` empty, when there is no guide: no points, the
  // straight line is free (segment_near_points with the clearance), the box (the two ends plus
  // the margin) has fewer than 2 or more than max_cells_per_side cells on a side, the goal
  // cannot be reached, or the path is shorter than |to - from| + cell / 2 (the straight line
  // then serves as well). The cells of `from` and `to` count as free even inside a grown point.
  // Segments keep the clearance up to the grid's resolution: they are checked every half cell,
  // against the cell each check point falls in.
  bool search(const Eigen::Vector2d& from, const Eigen::Vector2d& to,
              std::span<const Eigen::Vector2d> points, std::vector<Eigen::Vector2d>& path);

  const GuidePathOptions& options() const { return options_; }

 private:
  int index(const Eigen::Vector2d& p) const;  // the cell nearest p (clamped into the box)
  Eigen::Vector2d centre(int k) const;
  void rasterise(std::span<const Eigen::Vector2d> points);  // blocked_ for the current box
  bool find_cells();  // A* from start_ to goal_; parent_ holds the path
  bool free_line(const Eigen::Vector2d& a, const Eigen::Vector2d& b) const;
  void pull_string(std::vector<Eigen::Vector2d>& path) const;

  GuidePathOptions options_;
  // The current search's box: cell (i, j) is k = j * nx_ + i, its centre lo_ + (i, j) * cell.
  Eigen::Vector2d lo_ = Eigen::Vector2d::Zero();
  int nx_ = 0;
  int ny_ = 0;
  int start_ = 0;
  int goal_ = 0;
  // Buffers, one entry per cell (open_: the A* heap of (f, cell)).
  std::vector<char> blocked_;
  std::vector<double> cost_;
  std::vector<int> parent_;
  std::vector<std::pair<double, int>> open_;
};

}  // namespace react::planning
