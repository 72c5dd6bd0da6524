#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "react/core/occupancy_grid.hpp"

// How much free space surrounds each cell of an occupancy grid: for every cell a radius r such
// that no point of any occupied cell lies closer than r to any point of the cell. Built once per
// map from the exact Euclidean distance transform of the cell centres (OpenCV's
// distanceTransform, DIST_L2 with DIST_MASK_PRECISE): with d the distance from a cell's centre
// to the nearest occupied cell's centre, both points lie within half a cell diagonal h of their
// centres, so r = d - 2 h, rounded down a little for the float transform.
//
// The LiDAR's grid traversal jumps across a cell's free radius instead of stepping through the
// cells inside it, and the ground-truth clearance skips its cell search when the free radius
// already exceeds the search radius. Both give exactly the answers they give without it.
namespace react::sim {

class GridFreeSpace {
 public:
  // For `grid` with cells that reflect at `occupied_threshold` (a known value >= it; see
  // is_occupied). A grid without occupied cells has an infinite radius everywhere.
  GridFreeSpace(const OccupancyGrid& grid, std::uint8_t occupied_threshold);

  std::uint32_t width() const { return width_; }
  std::uint32_t height() const { return height_; }
  std::uint8_t occupied_threshold() const { return occupied_threshold_; }
  // Whether this was built for a grid of this size and threshold.
  bool matches(const OccupancyGrid& grid, std::uint8_t occupied_threshold) const {
    return grid.width == width_ && grid.height == height_ &&
           occupied_threshold == occupied_threshold_;
  }

  // The free radius of cell (x, y) [m], >= 0 (0 for an occupied cell and its neighbours);
  // x < width(), y < height().
  double radius(std::uint32_t x, std::uint32_t y) const {
    return radius_[static_cast<std::size_t>(y) * width_ + x];
  }

 private:
  std::uint32_t width_ = 0;
  std::uint32_t height_ = 0;
  std::uint8_t occupied_threshold_ = 0;
  std::vector<float> radius_;  // row-major like OccupancyGrid::cells
};

}  // namespace react::sim
