#include "react/manager/from_config.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <variant>

#include "react/config/scenario.hpp"

namespace react::manager {

void append_box_discs(const config::BoxObstacle& box, std::vector<DiscObstacle>& discs) {
  // n squares-ish along the long side, each covered by its circumscribed disc.
  const bool along_x = box.size.x() >= box.size.y();
  const double long_side = along_x ? box.size.x() : box.size.y();
  const double short_side = along_x ? box.size.y() : box.size.x();
  const auto n = static_cast<int>(std::ceil(long_side / short_side - 1e-9));
  const double piece = long_side / n;
  const double radius = 0.5 * std::hypot(piece, short_side);
  const Eigen::Vector2d axis =
      Eigen::Rotation2Dd(box.yaw) * (along_x ? Eigen::Vector2d::UnitX() : Eigen::Vector2d::UnitY());
  for (int k = 0; k < n; ++k) {
    const double offset = (k + 0.5) * piece - 0.5 * long_side;
    discs.push_back({box.center + offset * axis, radius});
  }
}

ManagerSetup setup_from_scenario(const config::ScenarioConfig& scenario,
                                 const ManagerOptions& base) {
  ManagerSetup setup;
  setup.options = base;
  setup.options.lateral_spacing = scenario.formation.lateral_spacing;
  setup.options.longitudinal_spacing = scenario.formation.longitudinal_spacing;
  setup.options.safety_margin = scenario.formation.safety_margin;
  setup.options.initial_columns = scenario.formation.initial_columns;
  for (const config::StaticObstacle& obstacle : scenario.static_obstacles) {
    if (const auto* circle = std::get_if<config::CircleObstacle>(&obstacle)) {
      setup.options.width.static_obstacles.push_back({circle->center, circle->radius});
    } else {
      append_box_discs(std::get<config::BoxObstacle>(obstacle),
                       setup.options.width.static_obstacles);
    }
  }
  setup.route = scenario.route.waypoints;
  setup.speed = scenario.route.speed;
  setup.robots = scenario.robot_ids();
  return setup;
}

}  // namespace react::manager
