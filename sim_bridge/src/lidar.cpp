#include "react/sim/lidar.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "react/sim/map.hpp"

namespace react::sim {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// cast_grid jumps across a cell's free radius when it spans more than this many cells (fewer
// are cheaper to step through).
constexpr double kMinJumpCells = 2.0;

Eigen::Vector2d rotate(const Eigen::Vector2d& v, double angle) {
  const double c = std::cos(angle);
  const double s = std::sin(angle);
  return {c * v.x() - s * v.y(), s * v.x() + c * v.y()};
}

// The cell holding coordinate q along one axis for a ray moving with component u: on a cell
// boundary a ray moving towards lower indices is in the lower cell (it never enters the upper
// one), and the result is clamped into [0, size).
std::int64_t start_cell(double q, double u, std::uint32_t size) {
  double cell = std::floor(q);
  if (u < 0.0 && cell == q) cell -= 1.0;
  return std::clamp(static_cast<std::int64_t>(cell), std::int64_t{0},
                    static_cast<std::int64_t>(size) - 1);
}

// Parameter of the next cell boundary crossed along one axis from cell `cell` (kInf if the ray
// does not move along it). Recomputed from the integer boundary each step, not accumulated, so
// that a return lies on the boundary to rounding of one division.
double next_boundary(std::int64_t cell, double q0, double u) {
  if (u > 0.0) return (static_cast<double>(cell + 1) - q0) / u;
  if (u < 0.0) return (static_cast<double>(cell) - q0) / u;
  return kInf;
}

// One oriented box as the rays from one origin see it: what a ray test needs that does not
// depend on the ray (the origin in the box frame, the box's rotation) is computed once, so a
// scan of R rays against B boxes costs no trigonometry per ray. cast() gives cast_box's result
// to the last bit (the same operations on the same values). may_hit() is a conservative test
// against the box's bounding circle: false only for a ray that misses the box.
class BoxTarget {
 public:
  BoxTarget(const vehicle::OrientedBox& box, const Eigen::Vector2d& origin)
      : cos_(std::cos(-box.heading)),
        sin_(std::sin(-box.heading)),
        offset_(origin - box.center),
        o_(rotate(offset_)),
        half_{box.half_length, box.half_width},
        // Grown by a micrometre so that rounding cannot make a ray that grazes a corner miss.
        radius_(std::hypot(box.half_length, box.half_width) + 1e-6),
        beyond_sq_(offset_.squaredNorm() - radius_ * radius_),
        inside_(std::abs(o_.x()) <= half_[0] && std::abs(o_.y()) <= half_[1]) {}

  // The distance from the origin to the box's bounding circle (<= 0 inside it): no ray meets
  // the box closer than this.
  double min_distance() const { return offset_.norm() - radius_; }

  bool may_hit(const Eigen::Vector2d& direction) const {
    if (beyond_sq_ <= 0.0) return true;  // the origin is inside the circle
    const double b = offset_.dot(direction);
    return b < 0.0 && b * b >= beyond_sq_;  // towards the circle, and the line meets it
  }

  std::optional<double> cast(const Eigen::Vector2d& direction) const {
    if (inside_) return 0.0;
    const Eigen::Vector2d d = rotate(direction);
    double near = -kInf;
    double far = kInf;
    for (int axis = 0; axis < 2; ++axis) {
      if (d[axis] == 0.0) {
        if (std::abs(o_[axis]) > half_[axis]) return std::nullopt;
        continue;
      }
      const double t1 = (-half_[axis] - o_[axis]) / d[axis];
      const double t2 = (half_[axis] - o_[axis]) / d[axis];
      near = std::max(near, std::min(t1, t2));
      far = std::min(far, std::max(t1, t2));
    }
    if (near > far || near < 0.0) return std::nullopt;
    return near;
  }

 private:
  // v rotated by -heading (as rotate(v, -heading), with its cosine and sine computed once).
  Eigen::Vector2d rotate(const Eigen::Vector2d& v) const {
    return {cos_ * v.x() - sin_ * v.y(), sin_ * v.x() + cos_ * v.y()};
  }

  double cos_, sin_;
  Eigen::Vector2d offset_;  // origin - centre, world frame
  Eigen::Vector2d o_;       // the origin in the box frame
  double half_[2];
  double radius_;
  double beyond_sq_;  // |offset|^2 - radius^2: > 0 when the origin is outside the circle
  bool inside_;
};

}  // namespace

std::vector<Disc> discs_of(const TrackedObstacles& obstacles) {
  std::vector<Disc> discs;
  discs.reserve(obstacles.obstacles.size());
  for (const auto& obstacle : obstacles.obstacles) {
    Disc disc;
    disc.center = obstacle.position;
    disc.radius = obstacle.radius;
    discs.push_back(disc);
  }
  return discs;
}

Result<bool> validate(const LidarOptions& options) {
  const auto bad = [](const std::string& what) { return Error{"lidar options: " + what}; };
  if (options.rays < 1 || static_cast<std::size_t>(options.rays) > LaserScan::kMaxRays) {
    return bad("rays must be in [1, " + std::to_string(LaserScan::kMaxRays) + "], got " +
               std::to_string(options.rays));
  }
  if (!std::isfinite(options.angle_min) || !std::isfinite(options.angle_max) ||
      !(options.angle_max > options.angle_min) ||
      options.angle_max - options.angle_min > 2.0 * std::numbers::pi + 1e-12) {
    return bad("angle_min < angle_max, finite, with a sweep of at most 2 pi");
  }
  if (!std::isfinite(options.range_min) || options.range_min < 0.0) {
    return bad("range_min must be finite and >= 0");
  }
  if (!std::isfinite(options.range_max) || !(options.range_max > options.range_min)) {
    return bad("range_max must be finite and > range_min");
  }
  if (!options.mount.position.allFinite() || !std::isfinite(options.mount.heading)) {
    return bad("mount must be finite");
  }
  if (!std::isfinite(options.noise_stddev) || options.noise_stddev < 0.0) {
    return bad("noise_stddev must be finite and >= 0");
  }
  return true;
}

std::optional<double> cast_grid(const OccupancyGrid& grid, const Eigen::Vector2d& origin,
                                const Eigen::Vector2d& direction, double max_range,
                                std::uint8_t occupied_threshold, const GridFreeSpace* free_space) {
  if (grid.width == 0 || grid.height == 0) return std::nullopt;
  if (free_space != nullptr && !free_space->matches(grid, occupied_threshold)) free_space = nullptr;
  // In grid coordinates (cells) the ray is q(s) = q0 + s * u, s the world distance [m].
  const Eigen::Vector2d q0 = world_to_grid(grid, origin);
  const Eigen::Vector2d u = rotate(direction, -grid.origin.heading) / grid.resolution;
  const double size[2] = {static_cast<double>(grid.width), static_cast<double>(grid.height)};

  // Clip [0, max_range] to the grid's rectangle (slabs).
  double enter = 0.0;
  double exit = max_range;
  for (int axis = 0; axis < 2; ++axis) {
    if (u[axis] == 0.0) {
      if (q0[axis] < 0.0 || q0[axis] > size[axis]) return std::nullopt;
      continue;
    }
    const double t1 = (0.0 - q0[axis]) / u[axis];
    const double t2 = (size[axis] - q0[axis]) / u[axis];
    enter = std::max(enter, std::min(t1, t2));
    exit = std::min(exit, std::max(t1, t2));
  }
  if (enter > exit) return std::nullopt;

  const Eigen::Vector2d q = q0 + enter * u;
  std::int64_t ix = start_cell(q.x(), u.x(), grid.width);
  std::int64_t iy = start_cell(q.y(), u.y(), grid.height);
  const std::int64_t step_x = u.x() > 0.0 ? 1 : -1;
  const std::int64_t step_y = u.y() > 0.0 ? 1 : -1;
  const auto occupied = [&](std::int64_t x, std::int64_t y) {
    if (x < 0 || y < 0 || x >= grid.width || y >= grid.height) return false;
    return is_occupied(cell_at(grid, static_cast<std::uint32_t>(x), static_cast<std::uint32_t>(y)),
                       occupied_threshold);
  };

  double t = enter;  // where the ray entered the current cell (or jumped into it)
  while (true) {
    if (occupied(ix, iy)) return t;
    if (free_space != nullptr) {
      // Nothing occupied within the cell's free radius of any of its points: jump across it
      // (into a free cell, as the radius is a strict bound) instead of stepping cell by cell.
      const double r =
          free_space->radius(static_cast<std::uint32_t>(ix), static_cast<std::uint32_t>(iy));
      if (r > kMinJumpCells * grid.resolution) {
        t += r;
        if (t > exit) return std::nullopt;
        const Eigen::Vector2d landing = q0 + t * u;
        ix = start_cell(landing.x(), u.x(), grid.width);
        iy = start_cell(landing.y(), u.y(), grid.height);
        continue;
      }
    }
    const double tx = next_boundary(ix, q0.x(), u.x());
    const double ty = next_boundary(iy, q0.y(), u.y());
    if (tx < ty) {
      t = tx;
      ix += step_x;
    } else if (ty < tx) {
      t = ty;
      iy += step_y;
    } else {
      // Through a corner exactly: the two cells beside it are touched at one point. Counting
      // them as hits means a ray never slips through a zero-width gap between diagonal cells.
      t = tx;
      if (t <= exit && (occupied(ix + step_x, iy) || occupied(ix, iy + step_y))) return t;
      ix += step_x;
      iy += step_y;
    }
    if (t > exit || ix < 0 || iy < 0 || ix >= grid.width || iy >= grid.height) {
      return std::nullopt;
    }
  }
}

std::optional<double> cast_disc(const Disc& disc, const Eigen::Vector2d& origin,
                                const Eigen::Vector2d& direction) {
  const Eigen::Vector2d oc = origin - disc.center;
  const double b = oc.dot(direction);
  const double c = oc.squaredNorm() - disc.radius * disc.radius;
  if (c <= 0.0) return 0.0;  // inside
  const double discriminant = b * b - c;
  if (discriminant < 0.0) return std::nullopt;
  const double s = -b - std::sqrt(discriminant);
  if (s < 0.0) return std::nullopt;  // behind (the origin being outside, both roots are)
  return s;
}

std::optional<double> cast_box(const vehicle::OrientedBox& box, const Eigen::Vector2d& origin,
                               const Eigen::Vector2d& direction) {
  return BoxTarget(box, origin).cast(direction);
}

Result<Lidar2D> Lidar2D::create(const LidarOptions& options) {
  auto valid = validate(options);
  if (!valid) return valid.error();
  return Lidar2D(options);
}

double Lidar2D::angle_increment() const {
  return (options_.angle_max - options_.angle_min) / options_.rays;
}

LaserScan Lidar2D::scan(RobotId robot_id, const Pose2& robot_pose, TimeNs stamp,
                        const ScanScene& scene) {
  LaserScan out;
  out.robot_id = robot_id;
  out.stamp = stamp;
  out.sensor_pose.position =
      robot_pose.position + rotate(options_.mount.position, robot_pose.heading);
  out.sensor_pose.heading = robot_pose.heading + options_.mount.heading;
  out.angle_min = static_cast<float>(options_.angle_min);
  out.angle_increment = static_cast<float>(angle_increment());
  out.range_min = static_cast<float>(options_.range_min);
  out.range_max = static_cast<float>(options_.range_max);
  out.ranges.resize(static_cast<std::size_t>(options_.rays));

  std::normal_distribution<double> noise(0.0, options_.noise_stddev);
  const Eigen::Vector2d& origin = out.sensor_pose.position;
  // The other robots within reach; a hit beyond range_max is no return, so a box wholly beyond
  // it changes no range.
  std::vector<BoxTarget> boxes;
  boxes.reserve(scene.robots.size());
  for (const auto& robot : scene.robots) {
    if (robot.id == robot_id) continue;
    BoxTarget box(robot.box, origin);
    if (box.min_distance() <= options_.range_max) boxes.push_back(box);
  }
  for (int i = 0; i < options_.rays; ++i) {
    const double angle = out.sensor_pose.heading + options_.angle_min + i * angle_increment();
    const Eigen::Vector2d direction(std::cos(angle), std::sin(angle));
    double best = kInf;
    const auto take = [&best](std::optional<double> hit) {
      if (hit && *hit < best) best = *hit;
    };
    if (scene.grid != nullptr) {
      take(cast_grid(*scene.grid, origin, direction, options_.range_max,
                     options_.occupied_threshold, scene.grid_free_space));
    }
    for (const auto& disc : scene.discs) take(cast_disc(disc, origin, direction));
    for (const BoxTarget& box : boxes) {
      if (box.may_hit(direction)) take(box.cast(direction));
    }
    double range = kInf;
    if (best >= options_.range_min && best <= options_.range_max) range = best;
    if (options_.noise_stddev > 0.0) {
      // Drawn for every ray, hit or not, so the sequence does not depend on the scene.
      const double sample = noise(noise_);
      if (std::isfinite(range)) {
        range = std::clamp(range + sample, options_.range_min, options_.range_max);
      }
    }
    out.ranges[static_cast<std::size_t>(i)] = static_cast<float>(range);
  }
  return out;
}

}  // namespace react::sim
