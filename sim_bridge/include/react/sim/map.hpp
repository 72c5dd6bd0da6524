#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <span>

#include "react/config/map.hpp"
#include "react/config/scenario.hpp"
#include "react/core/occupancy_grid.hpp"
#include "react/core/result.hpp"

// The simulator's map: the occupancy grid decoded from a map.yaml's image, the scenario's static
// obstacles burned into it, and the world <-> grid transforms the LiDAR and the metrics share.
namespace react::sim {

// Decodes the PNG named by `metadata.image` (libpng; colour images are converted to grey, an
// alpha channel is composited onto black, i.e. transparent pixels read as occupied) into a grid
// with the map.yaml convention:
//
//  - p = (255 - v) / 255 for a pixel value v, or v / 255 with negate;
//  - trinary: p > occupied_thresh -> kOccupied, p < free_thresh -> 0, else kUnknown;
//  - scale: as trinary, in between 99 * (p - free_thresh) / (occupied_thresh - free_thresh)
//    rounded (so a grey cell is never taken for a fully occupied one);
//  - raw: the pixel value itself, values above 100 read as kUnknown;
//  - image row 0 is the top of the map, grid row 0 the bottom (the origin is the lower-left
//    corner of the lower-left pixel).
//
// map_id and stamp are left 0 (the publisher sets them). Errors name the file: it cannot be
// opened or decoded, it is empty, or it has more than OccupancyGrid::kMaxCells pixels.
Result<OccupancyGrid> load_occupancy_grid(const config::MapMetadata& metadata);

// An empty (all free) grid covering [min, max] in the world at `resolution` (no rotation): the
// map of a scenario without a map file. Errors: resolution <= 0, empty or oversized extent.
Result<OccupancyGrid> make_free_grid(const Eigen::Vector2d& min, const Eigen::Vector2d& max,
                                     double resolution);

// Continuous grid coordinates of a world point, in cells: (0, 0) is the lower-left corner of
// cell (0, 0), (i + 0.5, j + 0.5) the centre of cell (i, j). Handles the origin's yaw.
Eigen::Vector2d world_to_grid(const OccupancyGrid& grid, const Eigen::Vector2d& world);
// The inverse of world_to_grid.
Eigen::Vector2d grid_to_world(const OccupancyGrid& grid, const Eigen::Vector2d& cells);
// The world position of the centre of cell (ix, iy).
Eigen::Vector2d cell_center(const OccupancyGrid& grid, std::uint32_t ix, std::uint32_t iy);

// The cell value at (ix, iy); the caller keeps ix < width and iy < height (no check).
inline std::uint8_t cell_at(const OccupancyGrid& grid, std::uint32_t ix, std::uint32_t iy) {
  return grid.cells[std::size_t{ix} + std::size_t{iy} * grid.width];
}

// Whether a cell value reflects the LiDAR and counts as an obstacle for the metrics: known and
// at least `threshold` (kOccupied by default: only what the map.yaml calls occupied).
inline bool is_occupied(std::uint8_t value, std::uint8_t threshold = OccupancyGrid::kOccupied) {
  return value != OccupancyGrid::kUnknown && value >= threshold;
}

// Burns the scenario's static obstacles into `grid` as kOccupied: a cell is occupied when its
// centre lies in the shape (the rule tools/make_maps.py uses for the example maps), and the cell
// holding the shape's centre always is, so that an obstacle thinner than a cell is not lost.
// Parts outside the grid are clipped. Returns the number of cells that changed.
std::size_t rasterize(OccupancyGrid& grid, std::span<const config::StaticObstacle> obstacles);

// The scenario's world as the simulator and the harness see it: its map (or, without one, a
// free grid 5 m around the route's bounding box at 0.05 m) with the static obstacles burned in.
// Errors: the map cannot be loaded (naming the file).
Result<OccupancyGrid> world_grid(const config::ScenarioConfig& scenario);

}  // namespace react::sim
