#include "react/manager/from_config.hpp"

#include <type_traits>
#include <variant>

#include "react/config/scenario.hpp"

namespace react::manager {

ManagerSetup setup_from_scenario(const config::ScenarioConfig& scenario,
                                 const ManagerOptions& base) {
  ManagerSetup setup;
  setup.options = base;
  setup.options.lateral_spacing = scenario.formation.lateral_spacing;
  setup.options.longitudinal_spacing = scenario.formation.longitudinal_spacing;
  setup.options.safety_margin = scenario.formation.safety_margin;
  setup.options.initial_columns = scenario.formation.initial_columns;
  for (const config::StaticObstacle& obstacle : scenario.static_obstacles) {
    DiscObstacle disc;
    std::visit(
        [&disc](const auto& o) {
          disc.center = o.center;
          if constexpr (std::is_same_v<std::decay_t<decltype(o)>, config::CircleObstacle>) {
            disc.radius = o.radius;
          } else {
            disc.radius = 0.5 * o.size.norm();
          }
        },
        obstacle);
    setup.options.width.static_obstacles.push_back(disc);
  }
  setup.route = scenario.route.waypoints;
  setup.speed = scenario.route.speed;
  setup.robots = scenario.robot_ids();
  return setup;
}

}  // namespace react::manager
