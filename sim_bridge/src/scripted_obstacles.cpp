#include "react/sim/scripted_obstacles.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <string>

namespace react::sim {

ScriptedPath::ScriptedPath(const config::DynamicObstacle& obstacle) : config_(obstacle) {
  points_ = obstacle.waypoints;
  if (obstacle.loop) points_.push_back(obstacle.waypoints.front());
  cumulative_.reserve(points_.size());
  cumulative_.push_back(0.0);
  for (std::size_t i = 1; i < points_.size(); ++i) {
    cumulative_.push_back(cumulative_.back() + (points_[i] - points_[i - 1]).norm());
  }
}

Result<ScriptedPath> ScriptedPath::create(const config::DynamicObstacle& obstacle) {
  const std::string name = "dynamic obstacle " + std::to_string(obstacle.id);
  if (obstacle.waypoints.size() < 2) return Error{name + ": needs at least 2 waypoints"};
  for (const auto& p : obstacle.waypoints) {
    if (!p.allFinite()) return Error{name + ": waypoints must be finite"};
  }
  if (!std::isfinite(obstacle.speed) || obstacle.speed <= 0.0) {
    return Error{name + ": speed must be finite and > 0"};
  }
  if (!std::isfinite(obstacle.start_s) || obstacle.start_s < 0.0) {
    return Error{name + ": start_s must be finite and >= 0"};
  }
  if (!std::isfinite(obstacle.radius) || obstacle.radius <= 0.0) {
    return Error{name + ": radius must be finite and > 0"};
  }
  ScriptedPath path(obstacle);
  if (!(path.length() > 0.0)) return Error{name + ": the waypoints span no distance"};
  return path;
}

ObstacleState ScriptedPath::state(double seconds) const {
  ObstacleState state;
  const double moving = seconds - config_.start_s;
  if (!(moving >= 0.0)) {
    state.position = points_.front();
    return state;
  }
  double s = config_.speed * moving;
  const double total = length();
  if (!config_.loop && s >= total) {
    state.position = points_.back();
    return state;
  }
  if (config_.loop) s = std::fmod(s, total);
  // Segment i runs from points_[i] to points_[i + 1]; upper_bound picks, on a waypoint, the
  // segment that starts there. Zero-length segments (a loop whose last waypoint is the first)
  // are skipped by the same search.
  const auto it = std::upper_bound(cumulative_.begin(), cumulative_.end(), s);
  const auto i = static_cast<std::size_t>(std::distance(cumulative_.begin(), it)) - 1;
  const Eigen::Vector2d delta = points_[i + 1] - points_[i];
  const double segment = cumulative_[i + 1] - cumulative_[i];
  const Eigen::Vector2d direction = delta / segment;
  state.position = points_[i] + direction * (s - cumulative_[i]);
  state.velocity = direction * config_.speed;
  return state;
}

Result<ScriptedObstacles> ScriptedObstacles::create(
    const std::vector<config::DynamicObstacle>& obstacles, TimeNs scenario_start) {
  if (obstacles.size() > TrackedObstacles::kMaxObstacles) {
    return Error{"dynamic obstacles: " + std::to_string(obstacles.size()) + ", at most " +
                 std::to_string(TrackedObstacles::kMaxObstacles)};
  }
  std::vector<ScriptedPath> paths;
  std::set<std::uint32_t> ids;
  for (const auto& obstacle : obstacles) {
    if (!ids.insert(obstacle.id).second) {
      return Error{"dynamic obstacle " + std::to_string(obstacle.id) + ": duplicate id"};
    }
    auto path = ScriptedPath::create(obstacle);
    if (!path) return path.error();
    paths.push_back(std::move(path).value());
  }
  return ScriptedObstacles(std::move(paths), scenario_start);
}

TrackedObstacles ScriptedObstacles::at(TimeNs stamp) const {
  TrackedObstacles out;
  out.stamp = stamp;
  out.obstacles.reserve(paths_.size());
  const double seconds = to_seconds(stamp - start_);
  for (const auto& path : paths_) {
    const ObstacleState state = path.state(seconds);
    TrackedObstacle obstacle;
    obstacle.id = path.config().id;
    obstacle.position = state.position;
    obstacle.velocity = state.velocity;
    obstacle.radius = path.config().radius;
    out.obstacles.push_back(obstacle);
  }
  return out;
}

}  // namespace react::sim
