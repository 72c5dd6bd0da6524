#pragma once

#include <cstdint>
#include <vector>

#include "react/core/geometry.hpp"
#include "react/core/time.hpp"

namespace react {

// An occupancy grid in the map.yaml + PNG convention (topic react/map). Cells are row-major
// from the origin (index = x + y * width): 0 free .. 100 occupied, kUnknown unknown.
struct OccupancyGrid {
  static constexpr std::uint8_t kUnknown = 255;
  static constexpr std::uint8_t kOccupied = 100;
  static constexpr std::size_t kMaxCells = std::size_t{2048} * 2048;

  std::uint32_t map_id = 0;
  TimeNs stamp = 0;
  double resolution = 0.0;  // cell edge [m]
  Pose2 origin;             // world pose of the lower-left corner of cell (0, 0)
  std::uint32_t width = 0;
  std::uint32_t height = 0;
  std::vector<std::uint8_t> cells;

  bool operator==(const OccupancyGrid&) const = default;
};

}  // namespace react
