#include "react/manager/navigable_width.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

namespace react::manager {
namespace {

std::string num(double v) { return std::to_string(v); }

std::optional<Error> check_options(const NavigableWidthOptions& o) {
  if (!std::isfinite(o.max_half_width) || o.max_half_width <= 0.0) {
    return Error{"manager: width.max_half_width must be finite and > 0, got " +
                 num(o.max_half_width)};
  }
  if (o.occupied_threshold > OccupancyGrid::kOccupied) {
    return Error{"manager: width.occupied_threshold must be <= 100, got " +
                 std::to_string(o.occupied_threshold)};
  }
  if (o.sample_step && (!std::isfinite(*o.sample_step) || *o.sample_step <= 0.0)) {
    return Error{"manager: width.sample_step must be finite and > 0, got " + num(*o.sample_step)};
  }
  for (std::size_t i = 0; i < o.static_obstacles.size(); ++i) {
    const DiscObstacle& d = o.static_obstacles[i];
    if (!d.center.allFinite() || !std::isfinite(d.radius) || d.radius < 0.0) {
      return Error{"manager: static obstacle " + std::to_string(i) +
                   " must have a finite centre and a finite radius >= 0"};
    }
  }
  return std::nullopt;
}

std::optional<Error> check_grid(const OccupancyGrid& grid) {
  if (!std::isfinite(grid.resolution) || grid.resolution <= 0.0) {
    return Error{"manager: map resolution must be finite and > 0, got " + num(grid.resolution)};
  }
  if (!grid.origin.position.allFinite() || !std::isfinite(grid.origin.heading)) {
    return Error{"manager: map origin must be finite"};
  }
  if (grid.cells.size() != std::size_t{grid.width} * grid.height) {
    return Error{"manager: map has " + std::to_string(grid.cells.size()) + " cells, expected " +
                 std::to_string(grid.width) + " x " + std::to_string(grid.height)};
  }
  return std::nullopt;
}

std::optional<Error> check_obstacles(const TrackedObstacles& obstacles) {
  for (const TrackedObstacle& o : obstacles.obstacles) {
    if (!o.position.allFinite() || !o.velocity.allFinite() || !std::isfinite(o.radius) ||
        o.radius < 0.0) {
      return Error{"manager: tracked obstacle " + std::to_string(o.id) + " is not finite"};
    }
  }
  return std::nullopt;
}

// Whether world point p is blocked by the grid.
bool grid_blocked(const OccupancyGrid& grid, const Eigen::Vector2d& p,
                  const NavigableWidthOptions& o) {
  const Eigen::Vector2d local =
      Eigen::Rotation2Dd(-grid.origin.heading) * (p - grid.origin.position) / grid.resolution;
  const double fx = std::floor(local.x());
  const double fy = std::floor(local.y());
  if (fx < 0.0 || fy < 0.0 || fx >= grid.width || fy >= grid.height) return true;
  const std::size_t index =
      static_cast<std::size_t>(fx) + static_cast<std::size_t>(fy) * grid.width;
  const std::uint8_t value = grid.cells[index];
  if (value == OccupancyGrid::kUnknown) return o.unknown_is_occupied;
  return value >= o.occupied_threshold;
}

}  // namespace

NavigableWidth::NavigableWidth(const RouteReference& route, NavigableWidthOptions options)
    : route_(route), options_(std::move(options)) {}

Result<WidthAt> NavigableWidth::at(double s, TimeNs when, const OccupancyGrid* grid,
                                   const TrackedObstacles* obstacles) const {
  if (auto error = check_options(options_)) return *error;
  if (!std::isfinite(s)) return Error{"manager: width requested at a non-finite arc length"};
  if (grid) {
    if (auto error = check_grid(*grid)) return *error;
  }
  if (obstacles) {
    if (auto error = check_obstacles(*obstacles)) return *error;
  }
  const double step = options_.sample_step.value_or(grid ? grid->resolution / 4.0 : 0.01);
  const double h = options_.max_half_width;
  const int n = static_cast<int>(std::ceil(h / step));

  // Discs blocking the line: tracked ones predicted to `when` (constant velocity), static ones.
  // A sample is blocked within half a step of a disc, so that points (radius 0) count too.
  std::vector<DiscObstacle> discs = options_.static_obstacles;
  if (obstacles) {
    const double dt = to_seconds(when - obstacles->stamp);
    for (const TrackedObstacle& o : obstacles->obstacles) {
      DiscObstacle d;
      d.center = o.position + dt * o.velocity;
      d.radius = o.radius;
      discs.push_back(d);
    }
  }
  const Eigen::Vector2d origin = route_.point_extended(s);
  const Eigen::Vector2d tangent = route_.tangent_at(s);
  const Eigen::Vector2d normal(-tangent.y(), tangent.x());  // to the left

  std::vector<char> blocked(static_cast<std::size_t>(2 * n + 1));
  for (int i = -n; i <= n; ++i) {
    const Eigen::Vector2d p = origin + (i * step) * normal;
    bool b = grid != nullptr && grid_blocked(*grid, p, options_);
    for (std::size_t k = 0; !b && k < discs.size(); ++k) {
      b = (p - discs[k].center).norm() <= discs[k].radius + 0.5 * step;
    }
    blocked[static_cast<std::size_t>(i + n)] = b ? 1 : 0;
  }
  // Every free run [i, j] (sample indices -n..n), right to left; the one around 0, else the
  // widest (ties: nearer the route) is the interval.
  WidthAt result;
  result.s = s;
  int lo = 0;
  int hi = -1;  // none yet
  auto is_free = [&](int i) { return blocked[static_cast<std::size_t>(i + n)] == 0; };
  for (int i = -n; i <= n;) {
    if (!is_free(i)) {
      ++i;
      continue;
    }
    int j = i;
    while (j + 1 <= n && is_free(j + 1)) ++j;
    result.free.push_back({std::max(-h, (i - 0.5) * step), std::min(h, (j + 0.5) * step)});
    const bool around = i <= 0 && 0 <= j;
    const bool wider = j - i > hi - lo;
    const bool as_wide_closer = j - i == hi - lo && std::abs(i + j) < std::abs(lo + hi);
    if (around || (!(lo <= 0 && 0 <= hi) && (wider || as_wide_closer))) {
      lo = i;
      hi = j;
    }
    i = j + 1;
  }
  if (hi >= lo) {
    result.left = std::min(h, (hi + 0.5) * step);
    result.right = std::min(h, (-lo + 0.5) * step);
    result.width = result.left + result.right;
    result.center_offset = 0.5 * (result.left - result.right);
  }
  return result;
}

Result<std::vector<formation::WidthSample>> NavigableWidth::profile(
    const ProfileRequest& request, const OccupancyGrid* grid,
    const TrackedObstacles* obstacles) const {
  if (!std::isfinite(request.front) || !std::isfinite(request.from) || !std::isfinite(request.to) ||
      request.to < request.from) {
    return Error{"manager: the width profile needs finite front, from <= to"};
  }
  if (!std::isfinite(request.step) || request.step <= 0.0) {
    return Error{"manager: the width profile step must be finite and > 0, got " +
                 num(request.step)};
  }
  if (!std::isfinite(request.speed) || request.speed <= 0.0) {
    return Error{"manager: the width profile speed must be finite and > 0, got " +
                 num(request.speed)};
  }
  std::vector<formation::WidthSample> samples;
  const int count = static_cast<int>(std::ceil((request.to - request.from) / request.step - 1e-9));
  samples.reserve(static_cast<std::size_t>(count) + 1);
  for (int k = 0; k <= count; ++k) {
    const double rel = k == count ? request.to : request.from + k * request.step;
    const TimeNs when = request.now + from_seconds(std::max(0.0, rel) / request.speed);
    // Beyond the route's ends the formation does not go: measure at the end points.
    const double s = std::clamp(request.front + rel, 0.0, route_.length());
    const Result<WidthAt> w = at(s, when, grid, obstacles);
    if (!w) return w.error();
    formation::WidthSample sample;
    sample.s = rel;
    sample.width = w->width;
    sample.center = w->center_offset;
    sample.free = w->free;
    if (!samples.empty() && !(sample.s > samples.back().s)) continue;
    samples.push_back(sample);
  }
  return samples;
}

}  // namespace react::manager
