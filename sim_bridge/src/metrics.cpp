#include "react/sim/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "react/sim/map.hpp"

namespace react::sim {
namespace {

using With = CollisionEvent::With;

double distance_to_static(const vehicle::OrientedBox& body,
                          const config::StaticObstacle& obstacle) {
  if (const auto* circle = std::get_if<config::CircleObstacle>(&obstacle)) {
    return vehicle::signed_distance(body, circle->center) - circle->radius;
  }
  const auto& box = std::get<config::BoxObstacle>(obstacle);
  vehicle::OrientedBox other;
  other.center = box.center;
  other.heading = box.yaw;
  other.half_length = box.size.x() / 2.0;
  other.half_width = box.size.y() / 2.0;
  return vehicle::signed_distance(body, other);
}

}  // namespace

GroundTruthMetrics::GroundTruthMetrics(const MetricsOptions& options, const OccupancyGrid* grid,
                                       std::vector<config::StaticObstacle> static_obstacles)
    : options_(options), grid_(grid), static_obstacles_(std::move(static_obstacles)) {
  if (grid_ != nullptr) free_space_.emplace(*grid_, options_.occupied_threshold);
}

Result<bool> GroundTruthMetrics::set_desired_formation(const std::vector<RobotId>& ids,
                                                       const Eigen::Matrix2Xd& offsets) {
  if (ids.empty()) return Error{"desired formation: no robots"};
  if (static_cast<Eigen::Index>(ids.size()) != offsets.cols()) {
    return Error{"desired formation: " + std::to_string(ids.size()) + " ids but " +
                 std::to_string(offsets.cols()) + " offsets"};
  }
  if (std::set<RobotId>(ids.begin(), ids.end()).size() != ids.size()) {
    return Error{"desired formation: duplicate robot ids"};
  }
  if (!offsets.allFinite()) return Error{"desired formation: offsets must be finite"};
  try {
    formation_.emplace(offsets, options_.formation);
  } catch (const std::invalid_argument& e) {
    return Error{std::string("desired formation: ") + e.what()};
  }
  formation_ids_ = ids;
  positions_.resize(2, offsets.cols());
  return true;
}

void GroundTruthMetrics::clear_desired_formation() {
  formation_.reset();
  formation_ids_.clear();
}

double GroundTruthMetrics::grid_clearance(const vehicle::OrientedBox& body) const {
  const OccupancyGrid& grid = *grid_;
  const double cap = options_.clearance_search_radius;
  const double body_radius = std::hypot(body.half_length, body.half_width);
  const double cell_radius = grid.resolution * std::sqrt(0.5);
  const Eigen::Vector2d c = world_to_grid(grid, body.center);
  // No occupied cell within the free radius of the cell under the body's centre: none within
  // that radius less the body's of the body, which is the answer when it reaches the cap.
  if (c.x() >= 0.0 && c.y() >= 0.0 && c.x() < grid.width && c.y() < grid.height &&
      free_space_->radius(static_cast<std::uint32_t>(c.x()), static_cast<std::uint32_t>(c.y())) -
              body_radius >=
          cap) {
    return cap;
  }
  const double reach = (body_radius + cap + cell_radius) / grid.resolution;
  const auto lo = [](double v) { return static_cast<std::int64_t>(std::floor(std::max(v, 0.0))); };
  const auto hi = [](double v, std::uint32_t size) {
    return std::min(static_cast<std::int64_t>(std::ceil(std::max(v, 0.0))),
                    static_cast<std::int64_t>(size));
  };
  vehicle::OrientedBox cell;
  cell.heading = grid.origin.heading;
  cell.half_length = grid.resolution / 2.0;
  cell.half_width = grid.resolution / 2.0;
  double best = cap;
  for (std::int64_t iy = lo(c.y() - reach); iy < hi(c.y() + reach, grid.height); ++iy) {
    for (std::int64_t ix = lo(c.x() - reach); ix < hi(c.x() + reach, grid.width); ++ix) {
      const auto x = static_cast<std::uint32_t>(ix);
      const auto y = static_cast<std::uint32_t>(iy);
      if (!is_occupied(cell_at(grid, x, y), options_.occupied_threshold)) continue;
      cell.center = cell_center(grid, x, y);
      // Cheap lower bound through the enclosing discs before the exact box-box distance.
      if ((cell.center - body.center).norm() - body_radius - cell_radius >= best) continue;
      best = std::min(best, vehicle::signed_distance(body, cell));
    }
  }
  return best;
}

void GroundTruthMetrics::note_contact(const Contact& contact, TimeNs stamp,
                                      const Eigen::Vector2d& position, std::set<Contact>& now) {
  if (!now.insert(contact).second) return;
  if (contacts_.count(contact) != 0) return;  // touching since the previous step
  ++summary_.collisions;
  const auto [with, robot, other] = contact;
  if (with == With::kRobot) {
    ++summary_.robot_collisions;
  } else {
    ++summary_.obstacle_collisions;
  }
  if (summary_.collision_events.size() < MetricsSummary::kMaxCollisionEvents) {
    summary_.collision_events.push_back({stamp, robot, with, other, position});
  }
}

std::string describe(const CollisionEvent& event) {
  std::string text = "robot " + std::to_string(event.robot) + " and ";
  switch (event.with) {
    case CollisionEvent::With::kRobot:
      return text + "robot " + std::to_string(event.other);
    case CollisionEvent::With::kMap:
      return text + "the map";
    case CollisionEvent::With::kStaticObstacle:
      return text + "static obstacle " + std::to_string(event.other);
    case CollisionEvent::With::kDynamicObstacle:
      return text + "dynamic obstacle " + std::to_string(event.other);
  }
  return text + "?";
}

void GroundTruthMetrics::add_step(TimeNs stamp, std::span<const RobotState> robots,
                                  const TrackedObstacles& obstacles) {
  ++summary_.steps;
  std::set<Contact> now;

  std::vector<vehicle::OrientedBox> bodies;
  bodies.reserve(robots.size());
  for (const auto& robot : robots)
    bodies.push_back(vehicle::footprint_at(robot.pose, options_.vehicle));

  for (std::size_t i = 0; i < robots.size(); ++i) {
    for (std::size_t j = i + 1; j < robots.size(); ++j) {
      const double distance = (robots[i].pose.position - robots[j].pose.position).norm();
      if (distance < summary_.min_robot_distance) {
        summary_.min_robot_distance = distance;
        summary_.min_robot_distance_stamp = stamp;
      }
      const double gap = vehicle::signed_distance(bodies[i], bodies[j]);
      summary_.min_robot_gap = std::min(summary_.min_robot_gap, gap);
      if (gap < 0.0) {
        const auto [a, b] = std::minmax(robots[i].robot_id, robots[j].robot_id);
        note_contact({With::kRobot, a, b}, stamp,
                     (robots[i].pose.position + robots[j].pose.position) / 2.0, now);
      }
    }
  }

  for (std::size_t i = 0; i < robots.size(); ++i) {
    const auto& body = bodies[i];
    const RobotId id = robots[i].robot_id;
    double clearance = MetricsSummary::kNone;
    if (grid_ != nullptr && grid_->width > 0 && grid_->height > 0) {
      const double d = grid_clearance(body);
      clearance = std::min(clearance, d);
      if (d < 0.0) note_contact({With::kMap, id, 0}, stamp, robots[i].pose.position, now);
    }
    for (std::size_t k = 0; k < static_obstacles_.size(); ++k) {
      const double d = distance_to_static(body, static_obstacles_[k]);
      clearance = std::min(clearance, d);
      if (d < 0.0) {
        note_contact({With::kStaticObstacle, id, static_cast<std::uint32_t>(k)}, stamp,
                     robots[i].pose.position, now);
      }
    }
    summary_.min_static_clearance = std::min(summary_.min_static_clearance, clearance);
    for (const auto& obstacle : obstacles.obstacles) {
      const double d = vehicle::signed_distance(body, obstacle.position) - obstacle.radius;
      clearance = std::min(clearance, d);
      summary_.min_moving_clearance = std::min(summary_.min_moving_clearance, d);
      summary_.min_moving_obstacle_distance =
          std::min(summary_.min_moving_obstacle_distance,
                   (robots[i].pose.position - obstacle.position).norm() - obstacle.radius);
      if (d < 0.0) {
        note_contact({With::kDynamicObstacle, id, obstacle.id}, stamp, robots[i].pose.position,
                     now);
      }
    }
    if (clearance < summary_.min_obstacle_clearance) {
      summary_.min_obstacle_clearance = clearance;
      summary_.min_obstacle_clearance_stamp = stamp;
    }
  }
  contacts_ = std::move(now);

  summary_.last_formation_error.reset();
  if (formation_) {
    bool complete = true;
    for (std::size_t k = 0; k < formation_ids_.size() && complete; ++k) {
      const auto it = std::find_if(robots.begin(), robots.end(), [&](const RobotState& r) {
        return r.robot_id == formation_ids_[k];
      });
      if (it == robots.end()) {
        complete = false;
      } else {
        positions_.col(static_cast<Eigen::Index>(k)) = it->pose.position;
      }
    }
    if (complete) {
      const double error = formation_->value(positions_);
      ++summary_.formation_steps;
      formation_error_sum_ += error;
      summary_.last_formation_error = error;
      summary_.max_formation_error = std::max(summary_.max_formation_error, error);
      summary_.mean_formation_error =
          formation_error_sum_ / static_cast<double>(summary_.formation_steps);
    }
  }
}

}  // namespace react::sim
