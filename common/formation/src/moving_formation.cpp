#include "react/formation/moving_formation.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace react::formation {

react::Result<MovingFormation> MovingFormation::create(Formation formation) {
  const std::string name = "formation " + std::to_string(formation.id);
  if (formation.slots.empty()) return react::Error{name + " has no slots"};
  react::Result<RouteReference> route = RouteReference::from_formation(formation);
  if (!route.ok()) return route.error();
  MovingFormation moving(std::move(formation), std::move(route).value());
  const auto& slots = moving.formation_.slots;
  moving.offsets_.resize(2, static_cast<Eigen::Index>(slots.size()));
  for (std::size_t k = 0; k < slots.size(); ++k) {
    if (!slots[k].offset.allFinite()) {
      return react::Error{name + ": slot " + std::to_string(k) + " has a non-finite offset"};
    }
    if (!moving.slot_of_.emplace(slots[k].robot_id, k).second) {
      return react::Error{name + ": robot " + std::to_string(slots[k].robot_id) + " has two slots"};
    }
    moving.offsets_.col(static_cast<Eigen::Index>(k)) = slots[k].offset;
  }
  return moving;
}

std::optional<std::size_t> MovingFormation::slot_index(RobotId robot) const {
  const auto it = slot_of_.find(robot);
  if (it == slot_of_.end()) return std::nullopt;
  return it->second;
}

Eigen::Vector2d MovingFormation::slot_position(std::size_t index, TimeNs t) const {
  const Pose2 centre = route_.pose_at(t);
  const double c = std::cos(centre.heading);
  const double s = std::sin(centre.heading);
  const Eigen::Vector2d& d = formation_.slots.at(index).offset;
  return centre.position + Eigen::Vector2d(c * d.x() - s * d.y(), s * d.x() + c * d.y());
}

bool MovingFormation::at_goal(TimeNs t, const std::map<RobotId, Eigen::Vector2d>& positions,
                              const Eigen::Vector2d& goal, double tolerance) const {
  if ((route_.pose_at(t).position - goal).norm() > tolerance) return false;
  for (const auto& [robot, index] : slot_of_) {
    const auto it = positions.find(robot);
    if (it == positions.end()) return false;
    if ((it->second - slot_position(index, t)).norm() > tolerance) return false;
  }
  return true;
}

SeedPathConflicts seed_path_conflicts(const Formation& formation, double tolerance) {
  SeedPathConflicts conflicts;
  const auto& paths = formation.seed_paths;
  for (std::size_t a = 0; a < paths.size(); ++a) {
    for (std::size_t b = a + 1; b < paths.size(); ++b) {
      const auto& p = paths[a].waypoints;
      const auto& q = paths[b].waypoints;
      const std::size_t steps = std::min(p.size(), q.size());
      for (std::size_t k = 0; k < steps; ++k) {
        if ((p[k] - q[k]).norm() < tolerance) ++conflicts.vertex;
        if (k + 1 < steps && (p[k] - q[k + 1]).norm() < tolerance &&
            (q[k] - p[k + 1]).norm() < tolerance) {
          ++conflicts.swap;
        }
      }
    }
  }
  return conflicts;
}

}  // namespace react::formation
