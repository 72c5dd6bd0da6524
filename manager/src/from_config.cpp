#include "react/manager/from_config.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <variant>

#include "react/config/scenario.hpp"

namespace react::manager {

void append_box_discs(const config::BoxObstacle& box, std::vector<DiscObstacle>& discs) {
  // A grid of pieces no larger than kMaxBoxPiece or the short side, each covered by its
  // circumscribed disc.
  // At most about kMaxBoxDiscs discs: a huge box gets larger pieces.
  const double side = std::max(std::min(kMaxBoxPiece, std::min(box.size.x(), box.size.y())),
                               std::sqrt(box.size.x() * box.size.y() / kMaxBoxDiscs));
  const auto nx = static_cast<int>(std::ceil(box.size.x() / side - 1e-9));
  const auto ny = static_cast<int>(std::ceil(box.size.y() / side - 1e-9));
  const Eigen::Vector2d piece(box.size.x() / nx, box.size.y() / ny);
  const double radius = 0.5 * piece.norm();
  const Eigen::Rotation2Dd to_world(box.yaw);
  for (int i = 0; i < nx; ++i) {
    for (int j = 0; j < ny; ++j) {
      const Eigen::Vector2d local((i + 0.5) * piece.x() - 0.5 * box.size.x(),
                                  (j + 0.5) * piece.y() - 0.5 * box.size.y());
      discs.push_back({box.center + to_world * local, radius});
    }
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
