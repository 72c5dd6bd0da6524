#pragma once

#include <Eigen/Core>
#include <vector>

#include "react/config/scenario.hpp"
#include "react/core/obstacles.hpp"
#include "react/core/result.hpp"
#include "react/core/time.hpp"

// The scenario's scripted moving discs as functions of time (ground truth: what the simulator
// publishes on react/obstacles and what its LiDAR sees). Pure: the caller passes the time.
namespace react::sim {

struct ObstacleState {
  Eigen::Vector2d position = Eigen::Vector2d::Zero();
  Eigen::Vector2d velocity = Eigen::Vector2d::Zero();
};

// One scripted obstacle's motion (config::DynamicObstacle): it waits at the first waypoint while
// t < start_s, then moves at `speed` along the polyline; at the last waypoint it stops (velocity
// 0 from the moment it arrives), or with loop it goes on along the closing segment to the first
// waypoint and round again. On a waypoint the velocity is that of the segment that starts there.
class ScriptedPath {
 public:
  // Errors: fewer than 2 waypoints, a non-finite waypoint, a zero-length path, speed or start_s
  // not finite, speed <= 0, start_s < 0, radius not finite and > 0.
  static Result<ScriptedPath> create(const config::DynamicObstacle& obstacle);

  const config::DynamicObstacle& config() const { return config_; }
  // Length of one pass [m] (with loop, including the closing segment).
  double length() const { return cumulative_.back(); }
  // State at `seconds` after the scenario start (any value; before 0 it is waiting too).
  ObstacleState state(double seconds) const;

 private:
  explicit ScriptedPath(const config::DynamicObstacle& obstacle);

  config::DynamicObstacle config_;
  std::vector<Eigen::Vector2d> points_;  // the waypoints, with loop the first one again at the end
  std::vector<double> cumulative_;       // arc length at each of points_
};

class ScriptedObstacles {
 public:
  // All of a scenario's dynamic obstacles; `scenario_start` is the stamp of t = 0 (start_s is
  // counted from it). Errors: an invalid obstacle (ScriptedPath::create, naming its id),
  // duplicate ids, more than TrackedObstacles::kMaxObstacles.
  static Result<ScriptedObstacles> create(const std::vector<config::DynamicObstacle>& obstacles,
                                          TimeNs scenario_start = 0);

  std::size_t size() const { return paths_.size(); }
  const ScriptedPath& path(std::size_t i) const { return paths_[i]; }
  TimeNs scenario_start() const { return start_; }

  // Every obstacle at `stamp`, in scenario order: position, velocity, radius (seq 0: the
  // publisher numbers the samples).
  TrackedObstacles at(TimeNs stamp) const;

 private:
  ScriptedObstacles(std::vector<ScriptedPath> paths, TimeNs start)
      : paths_(std::move(paths)), start_(start) {}

  std::vector<ScriptedPath> paths_;
  TimeNs start_ = 0;
};

}  // namespace react::sim
