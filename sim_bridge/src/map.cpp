#include "react/sim/map.hpp"

#include <png.h>

#include <algorithm>
#include <cassert>
#include <cmath>
#include <string>
#include <vector>

namespace react::sim {
namespace {

Error map_error(const config::MapMetadata& metadata, const std::string& what) {
  const std::string source = metadata.source.empty() ? std::string("map") : metadata.source;
  return Error{source + ": image " + metadata.image.string() + ": " + what};
}

// The occupancy value of one pixel under the map.yaml rules (see load_occupancy_grid).
std::uint8_t pixel_to_cell(std::uint8_t pixel, const config::MapMetadata& metadata) {
  if (metadata.mode == config::MapMode::kRaw) {
    return pixel <= OccupancyGrid::kOccupied ? pixel : OccupancyGrid::kUnknown;
  }
  const double v = static_cast<double>(pixel);
  const double p = metadata.negate ? v / 255.0 : (255.0 - v) / 255.0;
  if (p > metadata.occupied_thresh) return OccupancyGrid::kOccupied;
  if (p < metadata.free_thresh) return 0;
  if (metadata.mode == config::MapMode::kTrinary) return OccupancyGrid::kUnknown;
  const double span = metadata.occupied_thresh - metadata.free_thresh;
  const double scaled = span > 0.0 ? 99.0 * (p - metadata.free_thresh) / span : 99.0;
  return static_cast<std::uint8_t>(std::clamp(std::lround(scaled), 0L, 99L));
}

// Grid-index range [lo, hi) covering the continuous interval [a, b] of cell coordinates,
// clipped to [0, size).
std::pair<std::int64_t, std::int64_t> cell_range(double a, double b, std::uint32_t size) {
  const auto lo = static_cast<std::int64_t>(std::floor(std::max(a, 0.0)));
  const auto hi = static_cast<std::int64_t>(std::ceil(std::min(b, static_cast<double>(size))));
  return {std::max<std::int64_t>(lo, 0), std::min<std::int64_t>(hi, size)};
}

// A shape's centre and the radius of a disc enclosing it: the cells rasterize() tests.
struct Shape {
  Eigen::Vector2d center;  // world
  double bound = 0.0;      // radius of a disc enclosing it [m]
};

bool contains(const config::StaticObstacle& obstacle, const Eigen::Vector2d& point) {
  if (const auto* circle = std::get_if<config::CircleObstacle>(&obstacle)) {
    return (point - circle->center).squaredNorm() <= circle->radius * circle->radius;
  }
  const auto& box = std::get<config::BoxObstacle>(obstacle);
  const Eigen::Vector2d d = point - box.center;
  const double c = std::cos(box.yaw);
  const double s = std::sin(box.yaw);
  const double lx = c * d.x() + s * d.y();
  const double ly = -s * d.x() + c * d.y();
  return std::abs(lx) <= box.size.x() / 2.0 && std::abs(ly) <= box.size.y() / 2.0;
}

Shape shape_of(const config::StaticObstacle& obstacle) {
  if (const auto* circle = std::get_if<config::CircleObstacle>(&obstacle)) {
    return {circle->center, circle->radius};
  }
  const auto& box = std::get<config::BoxObstacle>(obstacle);
  return {box.center, box.size.norm() / 2.0};
}

}  // namespace

Result<OccupancyGrid> load_occupancy_grid(const config::MapMetadata& metadata) {
  if (!(metadata.resolution > 0.0) || !std::isfinite(metadata.resolution)) {
    return map_error(metadata, "resolution must be finite and > 0");
  }
  png_image png{};
  png.version = PNG_IMAGE_VERSION;
  if (png_image_begin_read_from_file(&png, metadata.image.c_str()) == 0) {
    const std::string why = png.message[0] != '\0' ? png.message : "cannot be read";
    png_image_free(&png);
    return map_error(metadata, "cannot be opened as a PNG (" + why + ")");
  }
  // Refuse oversized images before allocating their pixels.
  const std::size_t cells = std::size_t{png.width} * png.height;
  if (cells == 0) {
    png_image_free(&png);
    return map_error(metadata, "is empty");
  }
  if (cells > OccupancyGrid::kMaxCells) {
    const std::string size = std::to_string(png.width) + " x " + std::to_string(png.height);
    png_image_free(&png);
    return map_error(metadata, "has " + size + " pixels, more than the " +
                                   std::to_string(OccupancyGrid::kMaxCells) +
                                   " cells an occupancy grid may hold");
  }
  png.format = PNG_FORMAT_GRAY;
  std::vector<std::uint8_t> pixels(PNG_IMAGE_SIZE(png));
  if (png_image_finish_read(&png, nullptr, pixels.data(), 0, nullptr) == 0) {
    const std::string why = png.message;
    png_image_free(&png);
    return map_error(metadata, "cannot be decoded (" + why + ")");
  }

  OccupancyGrid grid;
  grid.resolution = metadata.resolution;
  grid.origin = metadata.origin;
  grid.width = png.width;
  grid.height = png.height;
  grid.cells.resize(cells);
  for (std::uint32_t row = 0; row < grid.height; ++row) {
    // Image row 0 is the top: it becomes the last grid row.
    const std::uint32_t iy = grid.height - 1 - row;
    for (std::uint32_t ix = 0; ix < grid.width; ++ix) {
      grid.cells[std::size_t{ix} + std::size_t{iy} * grid.width] =
          pixel_to_cell(pixels[std::size_t{row} * grid.width + ix], metadata);
    }
  }
  png_image_free(&png);
  return grid;
}

Result<OccupancyGrid> make_free_grid(const Eigen::Vector2d& min, const Eigen::Vector2d& max,
                                     double resolution) {
  if (!(resolution > 0.0) || !std::isfinite(resolution)) {
    return Error{"free grid: resolution must be finite and > 0"};
  }
  const Eigen::Vector2d extent = (max - min) / resolution;
  if (!extent.allFinite() || extent.x() <= 0.0 || extent.y() <= 0.0) {
    return Error{"free grid: the extent must be finite and non-empty"};
  }
  const double cells = std::ceil(extent.x()) * std::ceil(extent.y());
  if (cells > static_cast<double>(OccupancyGrid::kMaxCells)) {
    return Error{"free grid: " + std::to_string(cells) + " cells, more than " +
                 std::to_string(OccupancyGrid::kMaxCells)};
  }
  OccupancyGrid grid;
  grid.resolution = resolution;
  grid.origin.position = min;
  grid.width = static_cast<std::uint32_t>(std::ceil(extent.x()));
  grid.height = static_cast<std::uint32_t>(std::ceil(extent.y()));
  grid.cells.assign(std::size_t{grid.width} * grid.height, 0);
  return grid;
}

Eigen::Vector2d world_to_grid(const OccupancyGrid& grid, const Eigen::Vector2d& world) {
  const Eigen::Vector2d d = world - grid.origin.position;
  const double c = std::cos(grid.origin.heading);
  const double s = std::sin(grid.origin.heading);
  return Eigen::Vector2d(c * d.x() + s * d.y(), -s * d.x() + c * d.y()) / grid.resolution;
}

Eigen::Vector2d grid_to_world(const OccupancyGrid& grid, const Eigen::Vector2d& cells) {
  const Eigen::Vector2d local = cells * grid.resolution;
  const double c = std::cos(grid.origin.heading);
  const double s = std::sin(grid.origin.heading);
  return grid.origin.position +
         Eigen::Vector2d(c * local.x() - s * local.y(), s * local.x() + c * local.y());
}

Eigen::Vector2d cell_center(const OccupancyGrid& grid, std::uint32_t ix, std::uint32_t iy) {
  return grid_to_world(grid, Eigen::Vector2d(ix + 0.5, iy + 0.5));
}

std::size_t rasterize(OccupancyGrid& grid, std::span<const config::StaticObstacle> obstacles) {
  assert(grid.cells.size() == std::size_t{grid.width} * grid.height);
  std::size_t changed = 0;
  const auto mark = [&](std::int64_t ix, std::int64_t iy) {
    auto& cell = grid.cells[static_cast<std::size_t>(ix + iy * std::int64_t{grid.width})];
    if (cell != OccupancyGrid::kOccupied) {
      cell = OccupancyGrid::kOccupied;
      ++changed;
    }
  };
  for (const auto& obstacle : obstacles) {
    const Shape shape = shape_of(obstacle);
    // Scan the cells of the enclosing disc's bounding square (in grid coordinates, so the
    // origin's yaw needs no special case).
    const Eigen::Vector2d c = world_to_grid(grid, shape.center);
    const double r = shape.bound / grid.resolution;
    const auto [x0, x1] = cell_range(c.x() - r, c.x() + r, grid.width);
    const auto [y0, y1] = cell_range(c.y() - r, c.y() + r, grid.height);
    for (std::int64_t iy = y0; iy < y1; ++iy) {
      for (std::int64_t ix = x0; ix < x1; ++ix) {
        const Eigen::Vector2d center = grid_to_world(
            grid, Eigen::Vector2d(static_cast<double>(ix) + 0.5, static_cast<double>(iy) + 0.5));
        if (contains(obstacle, center)) mark(ix, iy);
      }
    }
    const double cx = std::floor(c.x());
    const double cy = std::floor(c.y());
    if (cx >= 0.0 && cy >= 0.0 && cx < grid.width && cy < grid.height) {
      mark(static_cast<std::int64_t>(cx), static_cast<std::int64_t>(cy));
    }
  }
  return changed;
}

Result<OccupancyGrid> world_grid(const config::ScenarioConfig& scenario) {
  OccupancyGrid grid;
  if (scenario.map_file) {
    try {
      Result<OccupancyGrid> loaded =
          load_occupancy_grid(config::load_map_metadata(*scenario.map_file));
      if (!loaded.ok()) return loaded.error();
      grid = std::move(loaded).value();
    } catch (const std::exception& e) {
      return Error{scenario.map_file->string() + ": " + e.what()};
    }
  } else {
    Eigen::Vector2d lo = scenario.route.waypoints.front();
    Eigen::Vector2d hi = lo;
    for (const Eigen::Vector2d& p : scenario.route.waypoints) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    Result<OccupancyGrid> free = make_free_grid(lo.array() - 5.0, hi.array() + 5.0, 0.05);
    if (!free.ok()) return free.error();
    grid = std::move(free).value();
  }
  rasterize(grid, scenario.static_obstacles);
  return grid;
}

}  // namespace react::sim
