#pragma once

#include <vector>

#include "react/core/occupancy_grid.hpp"

// Synthetic maps for the manager tests: an occupied grid with free rectangles carved out.
namespace react::manager::test {

struct FreeBox {
  double x0, x1, y0, y1;  // [m], a cell is free if its centre lies inside
};

inline OccupancyGrid corridor_grid(double size_x, double size_y, double resolution,
                                   const std::vector<FreeBox>& free) {
  OccupancyGrid grid;
  grid.resolution = resolution;
  grid.width = static_cast<std::uint32_t>(size_x / resolution + 0.5);
  grid.height = static_cast<std::uint32_t>(size_y / resolution + 0.5);
  grid.cells.assign(std::size_t{grid.width} * grid.height, OccupancyGrid::kOccupied);
  for (std::uint32_t y = 0; y < grid.height; ++y) {
    for (std::uint32_t x = 0; x < grid.width; ++x) {
      const double cx = (x + 0.5) * resolution;
      const double cy = (y + 0.5) * resolution;
      for (const FreeBox& box : free) {
        if (cx > box.x0 && cx < box.x1 && cy > box.y0 && cy < box.y1) {
          grid.cells[x + std::size_t{y} * grid.width] = 0;
        }
      }
    }
  }
  return grid;
}

}  // namespace react::manager::test
