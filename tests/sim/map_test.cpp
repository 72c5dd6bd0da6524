#include "react/sim/map.hpp"

#include <gtest/gtest.h>
#include <png.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

namespace react::sim {
namespace {

namespace fs = std::filesystem;

const fs::path kNarrowing = fs::path(REACT_SOURCE_DIR) / "config/maps/narrowing_arena/map.yaml";

// A scratch directory removed at the end of the test.
class TempDir {
 public:
  TempDir() : path_(fs::temp_directory_path() / ("react_sim_map_" + std::to_string(getpid()))) {
    fs::create_directories(path_);
  }
  ~TempDir() { fs::remove_all(path_); }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

// Writes an 8-bit grey PNG; `pixels` row-major with row 0 at the top.
void write_png(const fs::path& file, std::uint32_t width, std::uint32_t height,
               const std::vector<std::uint8_t>& pixels) {
  png_image png{};
  png.version = PNG_IMAGE_VERSION;
  png.width = width;
  png.height = height;
  png.format = PNG_FORMAT_GRAY;
  ASSERT_NE(png_image_write_to_file(&png, file.c_str(), 0, pixels.data(), 0, nullptr), 0)
      << png.message;
}

config::MapMetadata metadata_for(const fs::path& image) {
  config::MapMetadata metadata;
  metadata.source = "test map.yaml";
  metadata.image = image;
  metadata.resolution = 0.5;
  return metadata;
}

TEST(MapTest, NarrowingArenaLoads) {
  const auto metadata = config::load_map_metadata(kNarrowing);
  const auto grid = load_occupancy_grid(metadata);
  ASSERT_TRUE(grid.ok()) << grid.error().message;
  EXPECT_EQ(grid->width, 180U);   // 9 m at 0.05 m
  EXPECT_EQ(grid->height, 100U);  // 5 m
  EXPECT_DOUBLE_EQ(grid->resolution, 0.05);
  EXPECT_EQ(grid->cells.size(), 180U * 100U);
  EXPECT_TRUE(grid->origin.position.isZero());

  // The occupied cells are the ones whose centre lies in a wall (tools/make_maps.py).
  const auto at = [&](double x, double y) {
    const Eigen::Vector2d q = world_to_grid(*grid, Eigen::Vector2d(x, y));
    return cell_at(*grid, static_cast<std::uint32_t>(q.x()), static_cast<std::uint32_t>(q.y()));
  };
  // Border walls, 0.1 m thick: two cells.
  EXPECT_EQ(at(1.0, 0.025), OccupancyGrid::kOccupied);  // bottom
  EXPECT_EQ(at(1.0, 0.075), OccupancyGrid::kOccupied);
  EXPECT_EQ(at(1.0, 0.125), 0);
  EXPECT_EQ(at(1.0, 4.975), OccupancyGrid::kOccupied);  // top: image row 0
  EXPECT_EQ(at(1.0, 4.875), 0);
  EXPECT_EQ(at(0.025, 2.5), OccupancyGrid::kOccupied);  // left
  EXPECT_EQ(at(8.975, 2.5), OccupancyGrid::kOccupied);  // right
  EXPECT_EQ(at(8.875, 2.5), 0);
  // The narrowing: walls below y = 1.7 and above y = 3.3 for x in [3.5, 5.5].
  EXPECT_EQ(at(4.525, 1.675), OccupancyGrid::kOccupied);
  EXPECT_EQ(at(4.525, 1.725), 0);
  EXPECT_EQ(at(4.525, 3.325), OccupancyGrid::kOccupied);
  EXPECT_EQ(at(4.525, 3.275), 0);
  EXPECT_EQ(at(4.525, 2.5), 0);
  EXPECT_EQ(at(3.525, 1.0), OccupancyGrid::kOccupied);
  EXPECT_EQ(at(2.0, 1.0), 0);  // before the funnel
  EXPECT_EQ(at(7.0, 4.0), 0);  // after it
  // Free and occupied only (trinary map of 0 / 254 pixels).
  for (const auto cell : grid->cells) {
    EXPECT_TRUE(cell == 0 || cell == OccupancyGrid::kOccupied);
  }
}

TEST(MapTest, ConventionFlipsRowsAndAppliesThresholds) {
  TempDir dir;
  const fs::path file = dir.path() / "tiny.png";
  // Top row: black, mid grey, white; bottom row: 100 (p = 0.61), 230 (p = 0.098), 60.
  write_png(file, 3, 2, {0, 128, 255, 100, 230, 60});

  auto metadata = metadata_for(file);
  auto grid = load_occupancy_grid(metadata);
  ASSERT_TRUE(grid.ok()) << grid.error().message;
  ASSERT_EQ(grid->width, 3U);
  ASSERT_EQ(grid->height, 2U);
  // Grid row 1 is the image's top row.
  EXPECT_EQ(cell_at(*grid, 0, 1), OccupancyGrid::kOccupied);
  EXPECT_EQ(cell_at(*grid, 1, 1), OccupancyGrid::kUnknown);  // p = 0.498
  EXPECT_EQ(cell_at(*grid, 2, 1), 0);
  EXPECT_EQ(cell_at(*grid, 0, 0), OccupancyGrid::kUnknown);  // p = 0.608 <= 0.65
  EXPECT_EQ(cell_at(*grid, 1, 0), 0);
  EXPECT_EQ(cell_at(*grid, 2, 0), OccupancyGrid::kOccupied);  // p = 0.765

  metadata.negate = true;  // p = v / 255
  grid = load_occupancy_grid(metadata);
  ASSERT_TRUE(grid.ok());
  EXPECT_EQ(cell_at(*grid, 0, 1), 0);
  EXPECT_EQ(cell_at(*grid, 2, 1), OccupancyGrid::kOccupied);
  EXPECT_EQ(cell_at(*grid, 1, 0), OccupancyGrid::kOccupied);  // p = 0.902

  metadata.negate = false;
  metadata.mode = config::MapMode::kScale;
  grid = load_occupancy_grid(metadata);
  ASSERT_TRUE(grid.ok());
  // 99 * (0.498 - 0.196) / (0.65 - 0.196) = 65.9 -> 66.
  EXPECT_EQ(cell_at(*grid, 1, 1), 66);
  EXPECT_EQ(cell_at(*grid, 0, 1), OccupancyGrid::kOccupied);

  metadata.mode = config::MapMode::kRaw;
  grid = load_occupancy_grid(metadata);
  ASSERT_TRUE(grid.ok());
  EXPECT_EQ(cell_at(*grid, 0, 1), 0);
  EXPECT_EQ(cell_at(*grid, 0, 0), 100);
  EXPECT_EQ(cell_at(*grid, 2, 0), 60);
  EXPECT_EQ(cell_at(*grid, 1, 1), OccupancyGrid::kUnknown);  // 128 > 100
}

TEST(MapTest, MissingFileIsAnError) {
  const auto grid = load_occupancy_grid(metadata_for("/nonexistent/react/map.png"));
  ASSERT_FALSE(grid.ok());
  EXPECT_NE(grid.error().message.find("/nonexistent/react/map.png"), std::string::npos)
      << grid.error().message;
  EXPECT_NE(grid.error().message.find("test map.yaml"), std::string::npos);
}

TEST(MapTest, NotAPngIsAnError) {
  TempDir dir;
  const fs::path file = dir.path() / "text.png";
  {
    std::FILE* f = std::fopen(file.c_str(), "w");
    std::fputs("not a png", f);
    std::fclose(f);
  }
  const auto grid = load_occupancy_grid(metadata_for(file));
  ASSERT_FALSE(grid.ok());
  EXPECT_NE(grid.error().message.find("PNG"), std::string::npos) << grid.error().message;
}

TEST(MapTest, OversizedImageIsAnError) {
  TempDir dir;
  const fs::path file = dir.path() / "huge.png";
  write_png(file, 2049, 2048, std::vector<std::uint8_t>(std::size_t{2049} * 2048, 254));
  const auto grid = load_occupancy_grid(metadata_for(file));
  ASSERT_FALSE(grid.ok());
  EXPECT_NE(grid.error().message.find("2049 x 2048"), std::string::npos) << grid.error().message;
}

TEST(MapTest, WorldGridTransformsWithYaw) {
  OccupancyGrid grid;
  grid.resolution = 0.1;
  grid.origin.position = Eigen::Vector2d(1.0, 2.0);
  grid.origin.heading = std::numbers::pi / 2.0;
  const Eigen::Vector2d q = world_to_grid(grid, Eigen::Vector2d(0.5, 2.3));
  EXPECT_NEAR(q.x(), 3.0, 1e-12);  // 0.3 m along the grid's x (world y)
  EXPECT_NEAR(q.y(), 5.0, 1e-12);  // 0.5 m along the grid's y (world -x)
  EXPECT_TRUE(grid_to_world(grid, q).isApprox(Eigen::Vector2d(0.5, 2.3)));
}

TEST(MapTest, RasterizeBurnsCirclesAndBoxes) {
  auto made = make_free_grid(Eigen::Vector2d(0.0, 0.0), Eigen::Vector2d(2.0, 1.0), 0.1);
  ASSERT_TRUE(made.ok()) << made.error().message;
  OccupancyGrid* grid = &made.value();
  ASSERT_EQ(grid->width, 20U);
  ASSERT_EQ(grid->height, 10U);

  config::CircleObstacle circle;
  circle.center = Eigen::Vector2d(0.5, 0.5);
  circle.radius = 0.21;  // centres within 0.21 of (0.5, 0.5): offsets +-0.05, +-0.15
  config::BoxObstacle box;
  box.center = Eigen::Vector2d(1.5, 0.5);
  box.size = Eigen::Vector2d(0.4, 0.2);  // x in [1.3, 1.7], y in [0.4, 0.6]
  config::BoxObstacle beyond;            // half outside the grid: clipped
  beyond.center = Eigen::Vector2d(2.0, 0.95);
  beyond.size = Eigen::Vector2d(0.2, 0.15);  // x in [1.9, 2.1], y in [0.875, 1.025]
  const std::vector<config::StaticObstacle> obstacles{circle, box, beyond};
  const std::size_t changed = rasterize(*grid, obstacles);

  std::size_t occupied = 0;
  for (const auto cell : grid->cells) occupied += cell == OccupancyGrid::kOccupied ? 1 : 0;
  // Circle: 4 x 4 block minus the 4 corners at distance 0.212 > 0.21 -> 12.
  // Box: 4 x 2. Clipped box: x centres 1.95, y centres 0.95 -> 1 cell.
  EXPECT_EQ(occupied, 12U + 8U + 1U);
  EXPECT_EQ(changed, occupied);
  EXPECT_EQ(cell_at(*grid, 4, 4), OccupancyGrid::kOccupied);
  EXPECT_EQ(cell_at(*grid, 3, 3), 0);  // corner (0.35, 0.35): 0.212 away
  EXPECT_EQ(cell_at(*grid, 13, 4), OccupancyGrid::kOccupied);
  EXPECT_EQ(cell_at(*grid, 17, 4), 0);
  EXPECT_EQ(cell_at(*grid, 19, 9), OccupancyGrid::kOccupied);
  EXPECT_EQ(rasterize(*grid, obstacles), 0U);  // idempotent

  // An obstacle thinner than a cell still occupies the cell holding its centre.
  config::CircleObstacle tiny;
  tiny.center = Eigen::Vector2d(1.02, 0.12);
  tiny.radius = 0.01;
  const std::vector<config::StaticObstacle> small{tiny};
  EXPECT_EQ(rasterize(*grid, small), 1U);
  EXPECT_EQ(cell_at(*grid, 10, 1), OccupancyGrid::kOccupied);
}

}  // namespace
}  // namespace react::sim
