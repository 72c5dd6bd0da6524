#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <numbers>
#include <optional>
#include <random>
#include <vector>

#include "react/core/geometry.hpp"
#include "react/core/ids.hpp"
#include "react/core/obstacles.hpp"
#include "react/core/occupancy_grid.hpp"
#include "react/core/result.hpp"
#include "react/core/scan.hpp"
#include "react/core/time.hpp"
#include "react/sim/free_space.hpp"
#include "react/vehicle/footprint.hpp"

// A simulated 2-D LiDAR: exact ray casting against the occupancy grid's occupied cells (a grid
// traversal in the manner of Amanatides and Woo, so a return lies exactly on the boundary of the
// first occupied cell the ray enters), against discs (the scripted obstacles at the scan time)
// and against oriented boxes (the other robots' exact body boxes: a robot is 0.22 x 0.19 m, a
// disc through its corners would overstate it by 40 % across). Pure and deterministic; the
// optional noise comes from a seeded generator owned by the Lidar2D.
namespace react::sim {

struct Disc {
  Eigen::Vector2d center = Eigen::Vector2d::Zero();
  double radius = 0.0;
};

// A robot's body in the scene; the scanning robot's own body is skipped by id.
struct RobotBody {
  RobotId id = 0;
  vehicle::OrientedBox box;
};

// What the rays can hit at one instant. The grid is optional (open space without one).
struct ScanScene {
  const OccupancyGrid* grid = nullptr;
  // Optional: the grid's free space (built once per map), which makes the grid traversal jump
  // across free stretches; the returns are the same without it. Ignored unless it matches
  // `grid` and the LiDAR's occupied_threshold.
  const GridFreeSpace* grid_free_space = nullptr;
  std::vector<Disc> discs;
  std::vector<RobotBody> robots;
};

// The discs of tracked obstacles (ground truth at the scan time).
std::vector<Disc> discs_of(const TrackedObstacles& obstacles);

struct LidarOptions {
  // Ray i points at angle_min + i * (angle_max - angle_min) / rays in the sensor frame: the
  // sweep [angle_min, angle_max) split evenly, so a full turn has no duplicated ray.
  int rays = 360;                        // in [1, LaserScan::kMaxRays]; default 360 (1 deg)
  double angle_min = -std::numbers::pi;  // [rad]; default -pi
  double angle_max = std::numbers::pi;   // [rad], > angle_min, sweep <= 2 pi; default pi
  double range_min = 0.05;               // [m], >= 0; default 0.05
  double range_max = 8.0;                // [m], > range_min, finite; default 8.0
  // Sensor pose in the robot frame (rear-axle centre, x forward); default the body centre of
  // the paper's robot (0.22 m long, 0.035 m rear overhang), facing forward.
  Pose2 mount = default_mount();
  // A cell reflects when its value is known and >= this; default kOccupied (100).
  std::uint8_t occupied_threshold = OccupancyGrid::kOccupied;
  // Standard deviation of Gaussian range noise [m], >= 0; default 0 (exact ranges). Noisy
  // ranges are clamped into [range_min, range_max]; rays without a return stay +inf.
  double noise_stddev = 0.0;
  std::uint64_t seed = 0;  // of the noise generator; default 0

  static Pose2 default_mount() {
    Pose2 pose;
    pose.position = Eigen::Vector2d(0.075, 0.0);
    return pose;
  }
};

// An error naming the first bad option, else true.
Result<bool> validate(const LidarOptions& options);

// The world distance along a ray from `origin` in unit direction `direction` to the first
// occupied cell of `grid` within max_range, or nullopt. A ray starting in an occupied cell hits
// at 0; a ray starting outside the grid enters it (or misses).
// With `free_space` (of this grid and threshold; else it is not used) the traversal jumps
// across the free radius of each cell it reaches, with the same result.
std::optional<double> cast_grid(const OccupancyGrid& grid, const Eigen::Vector2d& origin,
                                const Eigen::Vector2d& direction, double max_range,
                                std::uint8_t occupied_threshold = OccupancyGrid::kOccupied,
                                const GridFreeSpace* free_space = nullptr);
// The same against a disc (0 from inside it) and an oriented box (0 from inside it).
std::optional<double> cast_disc(const Disc& disc, const Eigen::Vector2d& origin,
                                const Eigen::Vector2d& direction);
std::optional<double> cast_box(const vehicle::OrientedBox& box, const Eigen::Vector2d& origin,
                               const Eigen::Vector2d& direction);

class Lidar2D {
 public:
  // Errors: validate(options).
  static Result<Lidar2D> create(const LidarOptions& options = {});

  const LidarOptions& options() const { return options_; }
  double angle_increment() const;

  // The scan of robot `robot_id` at `robot_pose` (rear-axle centre, world frame) at `stamp`.
  // sensor_pose is the mount pose in the world; ranges follow scan.hpp (REP 117): the distance
  // to the nearest hit, +inf for no return, which includes a hit beyond range_max and one
  // closer than range_min (the sensor's dead zone: LaserScan has no -inf, docs/messages.md).
  // seq is left 0 (the publisher numbers the scans). With noise, successive calls draw
  // successive samples of the one seeded generator: deterministic for a call sequence.
  LaserScan scan(RobotId robot_id, const Pose2& robot_pose, TimeNs stamp, const ScanScene& scene);

 private:
  explicit Lidar2D(const LidarOptions& options) : options_(options), noise_(options.seed) {}

  LidarOptions options_;
  std::mt19937_64 noise_;
};

}  // namespace react::sim
