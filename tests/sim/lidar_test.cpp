#include "react/sim/lidar.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <random>

#include "react/sim/map.hpp"
#include "react/sim/scripted_obstacles.hpp"

namespace react::sim {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kTol = 1e-9;
constexpr float kInf = std::numeric_limits<float>::infinity();

// 2 m x 2 m at 0.1 m, all free except a wall column x in [1.5, 1.6], a wall column x in
// [0.2, 0.3] and a wall row y in [1.5, 1.6].
OccupancyGrid walled_grid() {
  auto grid = make_free_grid(Eigen::Vector2d(0.0, 0.0), Eigen::Vector2d(2.0, 2.0), 0.1).value();
  for (std::uint32_t iy = 0; iy < grid.height; ++iy) {
    grid.cells[15 + iy * grid.width] = OccupancyGrid::kOccupied;
    grid.cells[2 + iy * grid.width] = OccupancyGrid::kOccupied;
  }
  for (std::uint32_t ix = 0; ix < grid.width; ++ix) {
    grid.cells[ix + 15 * grid.width] = OccupancyGrid::kOccupied;
  }
  return grid;
}

Eigen::Vector2d unit(double angle) { return {std::cos(angle), std::sin(angle)}; }

// A lidar at the robot's rear-axle centre, so the sensor pose is the robot pose.
LidarOptions centred(int rays) {
  LidarOptions options;
  options.rays = rays;
  options.mount = Pose2{};
  options.range_min = 0.0;
  return options;
}

TEST(LidarTest, RayAlongXHitsTheCellBoundary) {
  const OccupancyGrid grid = walled_grid();
  const Eigen::Vector2d origin(0.55, 0.55);
  auto hit = cast_grid(grid, origin, unit(0.0), 8.0);
  ASSERT_TRUE(hit.has_value());
  EXPECT_NEAR(*hit, 1.5 - 0.55, kTol);
  hit = cast_grid(grid, origin, unit(kPi), 8.0);  // the other column's right side
  ASSERT_TRUE(hit.has_value());
  EXPECT_NEAR(*hit, 0.55 - 0.3, kTol);
  hit = cast_grid(grid, origin, unit(kPi / 2.0), 8.0);  // the row's lower side
  ASSERT_TRUE(hit.has_value());
  EXPECT_NEAR(*hit, 1.5 - 0.55, kTol);
  // Out of reach: no return.
  EXPECT_FALSE(cast_grid(grid, origin, unit(0.0), 0.9).has_value());
}

TEST(LidarTest, DiagonalRays) {
  const OccupancyGrid grid = walled_grid();
  const Eigen::Vector2d origin(0.55, 0.55);
  // 30 deg: reaches x = 1.5 at y = 0.55 + 0.95 tan 30 = 1.098, below the row.
  auto hit = cast_grid(grid, origin, unit(kPi / 6.0), 8.0);
  ASSERT_TRUE(hit.has_value());
  EXPECT_NEAR(*hit, 0.95 / std::cos(kPi / 6.0), kTol);
  // 60 deg: reaches y = 1.5 at x = 0.55 + 0.95 / tan 60 = 1.098, before the column.
  hit = cast_grid(grid, origin, unit(kPi / 3.0), 8.0);
  ASSERT_TRUE(hit.has_value());
  EXPECT_NEAR(*hit, 0.95 / std::sin(kPi / 3.0), kTol);
  // -135 deg: towards the lower-left, through x = 0.3 at y = 0.3.
  hit = cast_grid(grid, origin, unit(-3.0 * kPi / 4.0), 8.0);
  ASSERT_TRUE(hit.has_value());
  EXPECT_NEAR(*hit, 0.25 * std::sqrt(2.0), kTol);
}

TEST(LidarTest, RaysLeavingOrOutsideTheMap) {
  const OccupancyGrid grid = walled_grid();
  // From between the column and the border, straight down: leaves the map.
  EXPECT_FALSE(cast_grid(grid, Eigen::Vector2d(0.55, 0.55), unit(-kPi / 2.0), 8.0).has_value());
  // From outside, pointing away.
  EXPECT_FALSE(cast_grid(grid, Eigen::Vector2d(-1.0, 0.55), unit(kPi), 8.0).has_value());
  // From outside, pointing in: enters at x = 0 and hits the column at x = 0.2.
  const auto hit = cast_grid(grid, Eigen::Vector2d(-1.0, 0.55), unit(0.0), 8.0);
  ASSERT_TRUE(hit.has_value());
  EXPECT_NEAR(*hit, 1.2, kTol);
  // Starting in an occupied cell: 0.
  EXPECT_NEAR(cast_grid(grid, Eigen::Vector2d(1.55, 0.55), unit(0.3), 8.0).value(), 0.0, kTol);

  // A whole scan in an empty map: every ray without return reports +inf (REP 117).
  auto lidar = Lidar2D::create(centred(36)).value();
  const OccupancyGrid empty =
      make_free_grid(Eigen::Vector2d(0.0, 0.0), Eigen::Vector2d(2.0, 2.0), 0.1).value();
  ScanScene scene;
  scene.grid = &empty;
  Pose2 pose;
  pose.position = Eigen::Vector2d(1.0, 1.0);
  const LaserScan scan = lidar.scan(1, pose, 0, scene);
  ASSERT_EQ(scan.ranges.size(), 36U);
  for (const float range : scan.ranges) EXPECT_EQ(range, kInf);
  EXPECT_TRUE(scan_points(scan).empty());
}

TEST(LidarTest, RotatedGridOrigin) {
  OccupancyGrid grid = walled_grid();
  grid.origin.heading = kPi / 2.0;  // grid x = world y, grid y = world -x
  // The column ix = 15 is now the band y in [1.5, 1.6], x in [-2, 0].
  const auto hit = cast_grid(grid, Eigen::Vector2d(-0.55, 0.55), unit(kPi / 2.0), 8.0);
  ASSERT_TRUE(hit.has_value());
  EXPECT_NEAR(*hit, 0.95, kTol);
}

TEST(LidarTest, DiscGivesTheAnalyticDistance) {
  Disc disc;
  disc.center = Eigen::Vector2d(3.0, 0.0);
  disc.radius = 0.5;
  ScanScene scene;
  scene.discs.push_back(disc);
  LidarOptions options = centred(360);
  auto lidar = Lidar2D::create(options).value();
  const LaserScan scan = lidar.scan(1, Pose2{}, 42, scene);
  EXPECT_EQ(scan.stamp, 42);
  ASSERT_EQ(scan.ranges.size(), 360U);
  EXPECT_NEAR(scan.angle_increment, 2.0 * kPi / 360.0, 1e-7);
  EXPECT_NEAR(scan.angle_min, -kPi, 1e-7);
  // Ray i at -pi + i deg: i = 180 is straight ahead.
  for (int degrees = -9; degrees <= 9; ++degrees) {
    const double a = degrees * kPi / 180.0;
    const double expected = 3.0 * std::cos(a) - std::sqrt(0.25 - 9.0 * std::sin(a) * std::sin(a));
    const float range = scan.ranges[static_cast<std::size_t>(180 + degrees)];
    if (std::abs(3.0 * std::sin(a)) < 0.5) {
      EXPECT_NEAR(range, expected, 1e-5) << degrees;
    } else {
      EXPECT_EQ(range, kInf) << degrees;  // 10 deg and beyond miss (asin(1/6) = 9.6 deg)
    }
  }
  EXPECT_EQ(scan.ranges[0], kInf);  // behind
  EXPECT_NEAR(scan.ranges[180], 2.5F, 1e-6);
}

TEST(LidarTest, RangeLimits) {
  Disc far;
  far.center = Eigen::Vector2d(10.0, 0.0);
  far.radius = 0.5;
  Disc around;  // encloses the sensor: inside the dead zone
  around.center = Eigen::Vector2d(0.0, 3.0);
  around.radius = 3.01;
  ScanScene scene;
  scene.discs = {far};
  LidarOptions options = centred(4);  // rays at -pi, -pi/2, 0, pi/2
  options.range_min = 0.05;
  auto lidar = Lidar2D::create(options).value();
  EXPECT_EQ(lidar.scan(1, Pose2{}, 0, scene).ranges[2], kInf);  // 9.5 m > range_max 8 m
  scene.discs = {around};
  const LaserScan inside = lidar.scan(1, Pose2{}, 0, scene);
  EXPECT_EQ(inside.ranges[2], kInf);  // hit at 0 < range_min
  EXPECT_EQ(inside.ranges[1], kInf);  // the disc's far side is not seen from inside
}

TEST(LidarTest, RobotBodiesAsBoxesAndMountOffset) {
  ScanScene scene;
  RobotBody self;  // the scanning robot's own body is ignored
  self.id = 1;
  self.box = vehicle::footprint_at(Pose2{}, vehicle::VehicleOptions{});
  RobotBody other;
  other.id = 2;
  other.box.center = Eigen::Vector2d(0.0, 2.0);
  other.box.heading = 0.0;  // lying across the ray: its 0.19 m side faces it
  other.box.half_length = 0.11;
  other.box.half_width = 0.095;
  scene.robots = {self, other};
  LidarOptions options;  // default mount: 0.075 m ahead of the rear axle
  options.rays = 4;
  auto lidar = Lidar2D::create(options).value();
  Pose2 pose;
  pose.heading = kPi / 2.0;  // facing +y: the sensor sits at (0, 0.075)
  const LaserScan scan = lidar.scan(1, pose, 0, scene);
  EXPECT_NEAR(scan.sensor_pose.position.x(), 0.0, 1e-12);
  EXPECT_NEAR(scan.sensor_pose.position.y(), 0.075, 1e-12);
  // Ray 2 (angle 0 in the sensor frame) points along +y at the other robot's near side.
  EXPECT_NEAR(scan.ranges[2], 2.0 - 0.095 - 0.075, 1e-6);
  EXPECT_EQ(scan.ranges[0], kInf);

  const auto points = scan_points(scan);
  ASSERT_EQ(points.size(), 1U);
  EXPECT_NEAR(points[0].x(), 0.0, 1e-6);
  EXPECT_NEAR(points[0].y(), 2.0 - 0.095, 1e-6);
}

// The scan skips the robots beyond range_max and, per ray, those whose bounding circle the ray
// misses: its ranges are those of every box tested on every ray, to the last bit. Robots in
// and around the sensor, across range_max, beyond it, and one the sensor sits inside.
TEST(LidarTest, SkippingBoxesOutOfReachChangesNoRange) {
  LidarOptions options = centred(720);
  options.range_max = 3.0;
  auto lidar = Lidar2D::create(options).value();
  std::mt19937_64 random(7);
  std::uniform_real_distribution<double> coordinate(-4.5, 4.5);
  std::uniform_real_distribution<double> angle(-kPi, kPi);
  ScanScene scene;
  for (RobotId id = 2; id < 60; ++id) {
    RobotBody body;
    body.id = id;
    body.box.center = Eigen::Vector2d(coordinate(random), coordinate(random));
    body.box.heading = angle(random);
    body.box.half_length = 0.11;
    body.box.half_width = 0.095;
    scene.robots.push_back(body);
  }
  const Pose2 pose{Eigen::Vector2d(0.01, -0.02), 0.3};
  RobotBody around;  // the sensor is inside this one: every ray returns 0
  around.id = 99;
  around.box.center = pose.position + Eigen::Vector2d(0.05, 0.0);
  around.box.half_length = 0.11;
  around.box.half_width = 0.095;

  for (const bool with_around : {false, true}) {
    ScanScene tested = scene;
    if (with_around) tested.robots.push_back(around);
    const LaserScan scan = lidar.scan(1, pose, 0, tested);
    ASSERT_EQ(scan.ranges.size(), 720U);
    int returns = 0;
    for (std::size_t i = 0; i < scan.ranges.size(); ++i) {
      const double ray =
          pose.heading + options.angle_min + static_cast<double>(i) * lidar.angle_increment();
      const Eigen::Vector2d direction(std::cos(ray), std::sin(ray));
      double best = std::numeric_limits<double>::infinity();
      for (const RobotBody& body : tested.robots) {
        const auto hit = cast_box(body.box, pose.position, direction);
        if (hit && *hit < best) best = *hit;
      }
      const float expected = best <= options.range_max ? static_cast<float>(best) : kInf;
      EXPECT_EQ(scan.ranges[i], expected) << "ray " << i << (with_around ? " inside a box" : "");
      if (std::isfinite(scan.ranges[i])) ++returns;
    }
    if (with_around) {
      EXPECT_EQ(returns, 720);
    } else {
      EXPECT_GT(returns, 20);  // the scene does put robots in range
      EXPECT_LT(returns, 700);
    }
  }
}

TEST(LidarTest, MovingObstacleAtTwoTimes) {
  config::DynamicObstacle crossing;
  crossing.id = 1;
  crossing.radius = 0.2;
  crossing.waypoints = {Eigen::Vector2d(2.0, -1.0), Eigen::Vector2d(2.0, 1.0)};
  crossing.speed = 1.0;
  const auto obstacles = ScriptedObstacles::create({crossing}).value();
  auto lidar = Lidar2D::create(centred(4)).value();
  ScanScene scene;
  scene.discs = discs_of(obstacles.at(0));  // at (2, -1): off the ray
  EXPECT_EQ(lidar.scan(1, Pose2{}, 0, scene).ranges[2], kInf);
  scene.discs = discs_of(obstacles.at(kNanosecondsPerSecond));  // at (2, 0): in front
  EXPECT_NEAR(lidar.scan(1, Pose2{}, kNanosecondsPerSecond, scene).ranges[2], 1.8, 1e-6);
}

TEST(LidarTest, ScanPointsLieOnTheWall) {
  const OccupancyGrid grid = walled_grid();
  ScanScene scene;
  scene.grid = &grid;
  LidarOptions options = centred(90);
  options.angle_min = -kPi / 4.0;  // a 90 deg fan facing +x
  options.angle_max = kPi / 4.0;
  auto lidar = Lidar2D::create(options).value();
  Pose2 pose;
  pose.position = Eigen::Vector2d(0.55, 0.55);
  const LaserScan scan = lidar.scan(3, pose, 0, scene);
  const auto points = scan_points(scan);
  // Rays below -atan(0.55 / 0.95) = -30.07 deg leave the map through its lower edge before
  // reaching the column: -45 .. -31 deg, 15 rays without a return.
  ASSERT_EQ(points.size(), 75U);
  for (int i = 0; i < 15; ++i) EXPECT_EQ(scan.ranges[static_cast<std::size_t>(i)], kInf);
  for (const auto& p : points) {
    // Each return is on the column's left side (x = 1.5) or the row's lower side (y = 1.5).
    const bool on_column = std::abs(p.x() - 1.5) < 1e-5 && p.y() <= 1.5 + 1e-5;
    const bool on_row = std::abs(p.y() - 1.5) < 1e-5 && p.x() <= 1.5 + 1e-5;
    EXPECT_TRUE(on_column || on_row) << p.transpose();
  }
}

TEST(LidarTest, NoiseIsSeededAndDeterministic) {
  Disc wall;
  wall.center = Eigen::Vector2d(3.0, 0.0);
  wall.radius = 1.0;
  ScanScene scene;
  scene.discs = {wall};
  LidarOptions options = centred(20);
  options.angle_min = -0.1;
  options.angle_max = 0.1;
  options.noise_stddev = 0.01;
  options.seed = 5;
  auto a = Lidar2D::create(options).value();
  auto b = Lidar2D::create(options).value();
  const LaserScan first = a.scan(1, Pose2{}, 0, scene);
  EXPECT_EQ(first, b.scan(1, Pose2{}, 0, scene));  // same seed, same sequence
  EXPECT_NE(first, a.scan(1, Pose2{}, 0, scene));  // the next draw
  options.noise_stddev = 0.0;
  auto exact = Lidar2D::create(options).value();
  const LaserScan truth = exact.scan(1, Pose2{}, 0, scene);
  double worst = 0.0;
  for (std::size_t i = 0; i < truth.ranges.size(); ++i) {
    worst = std::max(worst, static_cast<double>(std::abs(first.ranges[i] - truth.ranges[i])));
  }
  EXPECT_GT(worst, 0.0);
  EXPECT_LT(worst, 0.06);  // 6 sigma
}

TEST(LidarTest, OptionsAreValidated) {
  LidarOptions options;
  EXPECT_TRUE(validate(options).ok());
  options.rays = 0;
  EXPECT_FALSE(Lidar2D::create(options).ok());
  options = LidarOptions{};
  options.range_max = options.range_min;
  EXPECT_FALSE(validate(options).ok());
  options = LidarOptions{};
  options.angle_max = options.angle_min + 7.0;
  EXPECT_FALSE(validate(options).ok());
  options = LidarOptions{};
  options.noise_stddev = -1.0;
  EXPECT_FALSE(validate(options).ok());
}

}  // namespace
}  // namespace react::sim
