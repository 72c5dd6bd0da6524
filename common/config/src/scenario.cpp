#include "react/config/scenario.hpp"

#include <algorithm>

#include "react/core/formation.hpp"
#include "react/core/obstacles.hpp"
#include "reader.hpp"

namespace react::config {
namespace {

using detail::MapReader;
using detail::ValueReader;

// At least two points, no zero-length segment.
std::vector<Eigen::Vector2d> read_waypoints(MapReader& map, std::string_view key,
                                            std::size_t max_size) {
  const std::vector<ValueReader> elements = map.required_sequence(key, 2, max_size);
  std::vector<Eigen::Vector2d> points;
  points.reserve(elements.size());
  for (const ValueReader& element : elements) {
    const Eigen::Vector2d point = element.as_vector2();
    if (!points.empty() && point == points.back()) {
      element.fail("same as the previous waypoint");
    }
    points.push_back(point);
  }
  return points;
}

std::vector<ScenarioRobot> read_robots(MapReader& root) {
  const std::vector<ValueReader> elements = root.required_sequence("robots", 1, kMaxRobots);
  std::vector<ScenarioRobot> robots;
  robots.reserve(elements.size());
  for (const ValueReader& element : elements) {
    MapReader entry = element.as_map();
    ScenarioRobot robot;
    entry.required("id", robot.id, detail::at_least(1));
    for (std::size_t j = 0; j < robots.size(); ++j) {
      if (robots[j].id == robot.id) {
        entry.fail_at("id", "duplicate robot id " + std::to_string(robot.id) + " (also robots[" +
                                std::to_string(j) + "])");
      }
    }
    entry.required("pose", robot.pose);
    entry.finish();
    robots.push_back(robot);
  }
  return robots;
}

StaticObstacle read_static_obstacle(const ValueReader& element) {
  enum class Shape { kCircle, kBox };
  MapReader entry = element.as_map();
  const Shape shape = entry.required_value("type").as_enum<Shape>(
      {{"circle", Shape::kCircle}, {"box", Shape::kBox}});
  const auto positive = detail::greater_than(0.0);
  if (shape == Shape::kCircle) {
    CircleObstacle circle;
    entry.required("center", circle.center);
    entry.required("radius", circle.radius, positive);
    entry.finish();
    return circle;
  }
  BoxObstacle box;
  entry.required("center", box.center);
  box.size = entry.required_value("size").as_vector2("[w, h]");
  if (box.size.x() <= 0.0 || box.size.y() <= 0.0) {
    entry.fail_at("size", "must be > 0 in both dimensions, got [" +
                              detail::format_number(box.size.x()) + ", " +
                              detail::format_number(box.size.y()) + "]");
  }
  entry.optional("yaw", box.yaw);
  entry.finish();
  return box;
}

DynamicObstacle read_dynamic_obstacle(const ValueReader& element,
                                      const std::vector<DynamicObstacle>& earlier,
                                      const std::string& sequence_path) {
  MapReader entry = element.as_map();
  DynamicObstacle obstacle;
  entry.required("id", obstacle.id);
  for (std::size_t j = 0; j < earlier.size(); ++j) {
    if (earlier[j].id == obstacle.id) {
      entry.fail_at("id", "duplicate obstacle id " + std::to_string(obstacle.id) + " (also " +
                              sequence_path + "[" + std::to_string(j) + "])");
    }
  }
  entry.required("radius", obstacle.radius, detail::greater_than(0.0));
  obstacle.waypoints = read_waypoints(entry, "waypoints", Formation::kMaxReferencePoints);
  entry.required("speed", obstacle.speed, detail::greater_than(0.0));
  entry.optional("start_s", obstacle.start_s, detail::at_least(0.0));
  entry.optional("loop", obstacle.loop);
  entry.finish();
  return obstacle;
}

ScenarioConfig read_scenario(const detail::Document& document) {
  ScenarioConfig scenario;
  scenario.source = document.source.name;
  MapReader root = detail::root_map(document);
  const auto positive = detail::greater_than(0.0);

  root.required("name", scenario.name, detail::not_empty());
  root.optional("description", scenario.description);
  root.optional("map", scenario.map_file, detail::existing_file());
  root.required("duration_s", scenario.duration_s, positive);
  scenario.robots = read_robots(root);

  MapReader route = root.required_map("route");
  scenario.route.waypoints = read_waypoints(route, "waypoints", Formation::kMaxReferencePoints);
  route.required("speed", scenario.route.speed, positive);
  route.finish();

  MapReader goal = root.required_map("goal");
  goal.required("position", scenario.goal.position);
  goal.optional("tolerance", scenario.goal.tolerance, positive);
  goal.finish();

  MapReader formation = root.optional_map("formation");
  formation.optional("lateral_spacing", scenario.formation.lateral_spacing, positive);
  formation.optional("longitudinal_spacing", scenario.formation.longitudinal_spacing, positive);
  formation.optional("safety_margin", scenario.formation.safety_margin, detail::at_least(0.0));
  const bool columns_given = formation.optional(
      "initial_columns", scenario.formation.initial_columns, detail::at_least(1));
  const int robot_count = static_cast<int>(scenario.robots.size());
  if (!columns_given) {
    scenario.formation.initial_columns = std::min(scenario.formation.initial_columns, robot_count);
  } else if (scenario.formation.initial_columns > robot_count) {
    formation.fail_at("initial_columns", "must be <= the number of robots (" +
                                             std::to_string(scenario.robots.size()) + "), got " +
                                             std::to_string(scenario.formation.initial_columns));
  }
  formation.finish();

  MapReader obstacles = root.optional_map("obstacles");
  for (const ValueReader& element : obstacles.optional_sequence("static")) {
    scenario.static_obstacles.push_back(read_static_obstacle(element));
  }
  const std::string dynamic_path = obstacles.path_of("dynamic");
  for (const ValueReader& element :
       obstacles.optional_sequence("dynamic", TrackedObstacles::kMaxObstacles)) {
    scenario.dynamic_obstacles.push_back(
        read_dynamic_obstacle(element, scenario.dynamic_obstacles, dynamic_path));
  }
  obstacles.finish();

  root.finish();
  return scenario;
}

// "1-7, 9, 12-13".
std::string describe_ids(std::vector<RobotId> ids) {
  std::sort(ids.begin(), ids.end());
  std::string text;
  for (std::size_t i = 0; i < ids.size();) {
    std::size_t last = i;
    while (last + 1 < ids.size() && ids[last + 1] == ids[last] + 1) {
      ++last;
    }
    if (!text.empty()) {
      text += ", ";
    }
    text += std::to_string(ids[i]);
    if (last > i) {
      text += "-" + std::to_string(ids[last]);
    }
    i = last + 1;
  }
  return text;
}

}  // namespace

std::vector<RobotId> ScenarioConfig::robot_ids() const {
  std::vector<RobotId> ids;
  ids.reserve(robots.size());
  for (const ScenarioRobot& robot : robots) {
    ids.push_back(robot.id);
  }
  return ids;
}

ScenarioConfig load_scenario(const std::filesystem::path& file) {
  return read_scenario(detail::read_document(file));
}

ScenarioConfig parse_scenario(std::string_view yaml, std::string_view source_name) {
  return read_scenario(detail::parse_document(yaml, source_name));
}

void check_scenario_against_fleet(const ScenarioConfig& scenario, const FleetConfig& fleet) {
  for (std::size_t i = 0; i < scenario.robots.size(); ++i) {
    const RobotId id = scenario.robots[i].id;
    if (fleet.find_robot(id) != nullptr) {
      continue;
    }
    std::string fleet_name = "the fleet";
    if (!fleet.source.empty()) {
      fleet_name += " of " + fleet.source;
    }
    throw ConfigError(scenario.source, "robots[" + std::to_string(i) + "].id",
                      "robot " + std::to_string(id) + " is not in " + fleet_name + " (ids " +
                          describe_ids(fleet.robot_ids()) + ")");
  }
}

}  // namespace react::config
