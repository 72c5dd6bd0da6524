// Every example file under config/ loads, with the loader its location calls for, and the
// examples agree with each other: scenario robots are in the fleet, start poses, routes, goals and
// obstacles lie inside their map, and every robot starts in free space clear of the others and of
// the obstacles.

#include <gtest/gtest.h>
#include <png.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "react/config/fleet.hpp"
#include "react/config/map.hpp"
#include "react/config/planner.hpp"
#include "react/config/scenario.hpp"
#include "react/config/system.hpp"
#include "react/config/vehicle.hpp"
#include "test_support.hpp"

namespace react::config {
namespace {

namespace fs = std::filesystem;
using testing::config_dir;

enum class ExampleKind { kSystem, kFleet, kVehicle, kPlanner, kScenario, kMap };

// Which loader reads the file at `relative` (to config/); nullopt if none is known.
std::optional<ExampleKind> kind_of(const fs::path& relative) {
  if (relative == "react.yaml") return ExampleKind::kSystem;
  if (relative == "fleet.yaml") return ExampleKind::kFleet;
  if (relative == "vehicle.yaml") return ExampleKind::kVehicle;
  if (relative == "planner.yaml") return ExampleKind::kPlanner;
  if (relative.parent_path() == "scenarios") return ExampleKind::kScenario;
  if (*relative.begin() == "maps" && relative.filename() == "map.yaml") return ExampleKind::kMap;
  return std::nullopt;
}

// Every *.yaml / *.yml under config/, sorted.
std::vector<fs::path> example_files() {
  std::vector<fs::path> files;
  for (const fs::directory_entry& entry : fs::recursive_directory_iterator(config_dir())) {
    const fs::path extension = entry.path().extension();
    if (entry.is_regular_file() && (extension == ".yaml" || extension == ".yml")) {
      files.push_back(entry.path());
    }
  }
  std::sort(files.begin(), files.end());
  return files;
}

std::vector<fs::path> scenario_files() {
  std::vector<fs::path> files;
  for (const fs::path& file : example_files()) {
    if (kind_of(file.lexically_relative(config_dir())) == ExampleKind::kScenario) {
      files.push_back(file);
    }
  }
  return files;
}

TEST(Examples, EveryYamlFileUnderConfigLoads) {
  const std::vector<fs::path> files = example_files();
  // react, fleet, vehicle, planner, four scenarios, three maps.
  EXPECT_GE(files.size(), 11U);
  for (const fs::path& file : files) {
    SCOPED_TRACE(file.string());
    const std::optional<ExampleKind> kind = kind_of(file.lexically_relative(config_dir()));
    if (!kind) {
      ADD_FAILURE() << "no loader is known for " << file << "; add it to kind_of()";
      continue;
    }
    try {
      switch (*kind) {
        case ExampleKind::kSystem:
          EXPECT_FALSE(load_system(file).fleet.robots.empty());
          break;
        case ExampleKind::kFleet:
          EXPECT_FALSE(load_fleet(file).robots.empty());
          break;
        case ExampleKind::kVehicle:
          EXPECT_GT(load_vehicle(file).max_curvature(), 0.0);
          break;
        case ExampleKind::kPlanner:
          EXPECT_GT(load_planner(file).rate_hz, 0.0);
          break;
        case ExampleKind::kScenario:
          EXPECT_FALSE(load_scenario(file).robots.empty());
          break;
        case ExampleKind::kMap:
          EXPECT_TRUE(fs::exists(load_map_metadata(file).image));
          break;
      }
    } catch (const ConfigError& error) {
      ADD_FAILURE() << error.what();
    }
  }
}

TEST(Examples, FleetIsThePapersSevenRobotsOnTheUserSpaceBus) {
  const FleetConfig fleet = load_fleet(config_dir() / "fleet.yaml");
  ASSERT_EQ(fleet.robots.size(), 7U);
  for (std::size_t i = 0; i < fleet.robots.size(); ++i) {
    const RobotConfig& robot = fleet.robots[i];
    EXPECT_EQ(robot.id, i + 1);
    EXPECT_EQ(robot.can.bus, CanBusKind::kUdp);
    EXPECT_EQ(robot.can.interface, "react-can" + std::to_string(robot.id));
    EXPECT_EQ(robot.can.traction_node, 1);
    EXPECT_EQ(robot.can.steering_node, 2);
  }
}

// The example files say "the values below are the defaults": hold them to it.
TEST(Examples, VehicleAndPlannerExamplesAreTheDefaults) {
  VehicleConfig vehicle = load_vehicle(config_dir() / "vehicle.yaml");
  vehicle.source.clear();
  EXPECT_EQ(vehicle, VehicleConfig{});
  PlannerConfig planner = load_planner(config_dir() / "planner.yaml");
  planner.source.clear();
  EXPECT_EQ(planner, PlannerConfig{});
}

TEST(Examples, ThePapersFourScenariosExist) {
  for (const char* name : {"convergence", "obstacle_rich", "dynamic_obstacle", "transition"}) {
    EXPECT_TRUE(fs::exists(config_dir() / "scenarios" / (std::string(name) + ".yaml"))) << name;
  }
}

// ----------------------------------------------------------------------------------------------
// Geometry of the scenarios against their maps.

// An 8-bit grayscale image decoded with libpng; row 0 is the top.
struct GrayImage {
  std::uint32_t width = 0;
  std::uint32_t height = 0;
  std::vector<std::uint8_t> pixels;

  std::uint8_t at(std::uint32_t column, std::uint32_t row) const {
    return pixels[std::size_t{row} * width + column];
  }
};

std::optional<GrayImage> decode_gray_png(const fs::path& file) {
  png_image png{};
  png.version = PNG_IMAGE_VERSION;
  if (png_image_begin_read_from_file(&png, file.c_str()) == 0) return std::nullopt;
  png.format = PNG_FORMAT_GRAY;
  GrayImage image;
  image.width = png.width;
  image.height = png.height;
  image.pixels.resize(PNG_IMAGE_SIZE(png));
  if (png_image_finish_read(&png, nullptr, image.pixels.data(), 0, nullptr) == 0) {
    png_image_free(&png);
    return std::nullopt;
  }
  return image;
}

// Width and height [pixels] of a PNG.
std::optional<std::array<std::uint32_t, 2>> png_size(const fs::path& file) {
  png_image png{};
  png.version = PNG_IMAGE_VERSION;
  if (png_image_begin_read_from_file(&png, file.c_str()) == 0) return std::nullopt;
  const std::array<std::uint32_t, 2> size{png.width, png.height};
  png_image_free(&png);
  return size;
}

// The disc covering a robot's body: centred between the rear overhang and the front, through the
// corners. The pose is the rear-axle centre; the axles sit symmetrically in the body.
struct Disc {
  Eigen::Vector2d center;
  double radius = 0.0;
};

Disc body_disc(const Pose2& pose, const VehicleConfig& vehicle) {
  const double rear_overhang = (vehicle.dimensions.length - vehicle.wheelbase) / 2.0;
  const double ahead = vehicle.dimensions.length / 2.0 - rear_overhang;
  const Eigen::Vector2d forward(std::cos(pose.heading), std::sin(pose.heading));
  return {pose.position + ahead * forward,
          std::hypot(vehicle.dimensions.length, vehicle.dimensions.width) / 2.0};
}

// Distance from `point` to a static obstacle's boundary (negative inside).
double distance_to(const StaticObstacle& obstacle, const Eigen::Vector2d& point) {
  if (const auto* circle = std::get_if<CircleObstacle>(&obstacle)) {
    return (point - circle->center).norm() - circle->radius;
  }
  const auto& box = std::get<BoxObstacle>(obstacle);
  const Eigen::Vector2d d = point - box.center;
  const double c = std::cos(box.yaw);
  const double s = std::sin(box.yaw);
  const Eigen::Vector2d local(c * d.x() + s * d.y(), -s * d.x() + c * d.y());
  const Eigen::Vector2d excess = local.cwiseAbs() - box.size / 2.0;
  if (excess.x() <= 0.0 && excess.y() <= 0.0) {
    return std::max(excess.x(), excess.y());
  }
  return excess.cwiseMax(0.0).norm();
}

// Everything a scenario check needs, loaded once per scenario.
struct LoadedScenario {
  ScenarioConfig scenario;
  MapMetadata map;
  Eigen::Vector2d map_min;
  Eigen::Vector2d map_max;
};

LoadedScenario load_with_map(const fs::path& file) {
  LoadedScenario loaded;
  loaded.scenario = load_scenario(file);
  EXPECT_TRUE(loaded.scenario.map_file.has_value()) << "every example scenario has a map";
  if (!loaded.scenario.map_file) {
    return loaded;
  }
  loaded.map = load_map_metadata(*loaded.scenario.map_file);
  EXPECT_DOUBLE_EQ(loaded.map.origin.heading, 0.0) << "the checks below assume an unrotated map";
  const auto size = png_size(loaded.map.image);
  EXPECT_TRUE(size.has_value()) << loaded.map.image << " is not a PNG";
  loaded.map_min = loaded.map.origin.position;
  loaded.map_max = loaded.map_min;
  if (size) {
    loaded.map_max += loaded.map.resolution * Eigen::Vector2d((*size)[0], (*size)[1]);
  }
  return loaded;
}

bool disc_inside(const Disc& disc, const Eigen::Vector2d& min, const Eigen::Vector2d& max) {
  return (disc.center.array() - disc.radius >= min.array()).all() &&
         (disc.center.array() + disc.radius <= max.array()).all();
}

TEST(Examples, ScenariosAgreeWithTheFleetVehicleAndMaps) {
  const FleetConfig fleet = load_fleet(config_dir() / "fleet.yaml");
  const VehicleConfig vehicle = load_vehicle(config_dir() / "vehicle.yaml");
  const std::vector<fs::path> files = scenario_files();
  EXPECT_GE(files.size(), 4U);
  for (const fs::path& file : files) {
    SCOPED_TRACE(file.string());
    const LoadedScenario loaded = load_with_map(file);
    const ScenarioConfig& scenario = loaded.scenario;
    EXPECT_EQ(scenario.name, file.stem().string()) << "name the scenario after its file";
    EXPECT_NO_THROW(check_scenario_against_fleet(scenario, fleet));
    EXPECT_LE(scenario.route.speed, vehicle.limits.max_speed);

    std::vector<Disc> robots;
    for (const ScenarioRobot& robot : scenario.robots) {
      robots.push_back(body_disc(robot.pose, vehicle));
      EXPECT_TRUE(disc_inside(robots.back(), loaded.map_min, loaded.map_max))
          << "robot " << robot.id << " starts outside the map";
    }
    for (std::size_t i = 0; i < robots.size(); ++i) {
      for (std::size_t j = i + 1; j < robots.size(); ++j) {
        EXPECT_GE((robots[i].center - robots[j].center).norm(), robots[i].radius + robots[j].radius)
            << "robots " << scenario.robots[i].id << " and " << scenario.robots[j].id
            << " overlap at the start";
      }
      for (const StaticObstacle& obstacle : scenario.static_obstacles) {
        EXPECT_GE(distance_to(obstacle, robots[i].center), robots[i].radius)
            << "robot " << scenario.robots[i].id << " starts in a static obstacle";
      }
      for (const DynamicObstacle& obstacle : scenario.dynamic_obstacles) {
        EXPECT_GE((obstacle.waypoints.front() - robots[i].center).norm(),
                  obstacle.radius + robots[i].radius)
            << "robot " << scenario.robots[i].id << " starts in dynamic obstacle " << obstacle.id;
      }
    }
    for (const Eigen::Vector2d& point : scenario.route.waypoints) {
      EXPECT_TRUE(disc_inside({point, 0.0}, loaded.map_min, loaded.map_max))
          << "route point " << point.transpose() << " is outside the map";
    }
    EXPECT_TRUE(disc_inside({scenario.goal.position, 0.0}, loaded.map_min, loaded.map_max));
    for (const StaticObstacle& obstacle : scenario.static_obstacles) {
      EXPECT_GT(distance_to(obstacle, scenario.goal.position), scenario.goal.tolerance)
          << "the goal is blocked";
    }
    for (const DynamicObstacle& obstacle : scenario.dynamic_obstacles) {
      for (const Eigen::Vector2d& point : obstacle.waypoints) {
        EXPECT_TRUE(disc_inside({point, obstacle.radius}, loaded.map_min, loaded.map_max))
            << "dynamic obstacle " << obstacle.id << " leaves the map";
      }
    }
  }
}

// Whether every pixel whose centre lies in `disc` is free by the map's thresholds.
bool disc_free(const Disc& disc, const MapMetadata& map, const GrayImage& image) {
  for (std::uint32_t row = 0; row < image.height; ++row) {
    for (std::uint32_t column = 0; column < image.width; ++column) {
      const Eigen::Vector2d center =
          map.origin.position +
          map.resolution * Eigen::Vector2d(column + 0.5, image.height - 1 - row + 0.5);
      if ((center - disc.center).norm() > disc.radius) continue;
      const double value = image.at(column, row) / 255.0;
      const double occupancy = map.negate ? value : 1.0 - value;
      if (occupancy >= map.free_thresh) return false;
    }
  }
  return true;
}

TEST(Examples, ScenariosStartInFreeSpace) {
  const VehicleConfig vehicle = load_vehicle(config_dir() / "vehicle.yaml");
  for (const fs::path& file : scenario_files()) {
    SCOPED_TRACE(file.string());
    const LoadedScenario loaded = load_with_map(file);
    const std::optional<GrayImage> image = decode_gray_png(loaded.map.image);
    ASSERT_TRUE(image.has_value()) << "cannot decode " << loaded.map.image;
    for (const ScenarioRobot& robot : loaded.scenario.robots) {
      EXPECT_TRUE(disc_free(body_disc(robot.pose, vehicle), loaded.map, *image))
          << "robot " << robot.id << " does not start in free space";
    }
    for (const Eigen::Vector2d& point : loaded.scenario.route.waypoints) {
      EXPECT_TRUE(disc_free({point, 0.0}, loaded.map, *image))
          << "route point " << point.transpose() << " is not free";
    }
    EXPECT_TRUE(disc_free({loaded.scenario.goal.position, loaded.scenario.goal.tolerance},
                          loaded.map, *image))
        << "the goal is not free";
    for (const DynamicObstacle& obstacle : loaded.scenario.dynamic_obstacles) {
      for (const Eigen::Vector2d& point : obstacle.waypoints) {
        EXPECT_TRUE(disc_free({point, obstacle.radius}, loaded.map, *image))
            << "dynamic obstacle " << obstacle.id << " waypoint " << point.transpose()
            << " is not free";
      }
    }
  }
}

// The decoder above really reads the maps: the narrowing arena's walls are where the script put
// them.
TEST(Examples, MapDecodingSeesTheWalls) {
  const MapMetadata map = load_map_metadata(config_dir() / "maps" / "narrowing_arena" / "map.yaml");
  const std::optional<GrayImage> image = decode_gray_png(map.image);
  ASSERT_TRUE(image.has_value());
  EXPECT_EQ(image->width, 180U);
  EXPECT_EQ(image->height, 100U);
  // Radius 0.04 m: at least one pixel centre (0.05 m apart) lies in each disc.
  EXPECT_FALSE(disc_free({{0.05, 2.5}, 0.04}, map, *image));  // left border wall
  EXPECT_FALSE(disc_free({{4.5, 1.0}, 0.04}, map, *image));   // lower wall of the narrowing
  EXPECT_FALSE(disc_free({{4.5, 4.0}, 0.04}, map, *image));   // upper wall of the narrowing
  EXPECT_TRUE(disc_free({{4.5, 2.5}, 0.75}, map, *image));    // the 1.6 m passage
  EXPECT_FALSE(disc_free({{4.5, 2.5}, 0.85}, map, *image));
}

}  // namespace
}  // namespace react::config
