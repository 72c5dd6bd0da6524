#include "react/config/scenario.hpp"

#include <gtest/gtest.h>

#include "test_support.hpp"

namespace react::config {
namespace {

using testing::data_dir;
using testing::data_file;
using testing::error_text;

// A valid scenario; tests replace one line (`replace`) or append lines.
constexpr std::string_view kBase = R"(name: test
duration_s: 30
robots:
  - {id: 1, pose: [0.5, 1.0, 0.0]}
  - {id: 2, pose: [0.5, 2.0, 0.1]}
route:
  waypoints: [[1, 1.5], [5, 1.5]]
  speed: 0.3
goal:
  position: [5, 1.5]
formation: {initial_columns: 2}
)";

std::string scenario_with(std::string_view old_line, std::string_view new_line) {
  std::string yaml(kBase);
  const std::size_t at = yaml.find(old_line);
  if (at == std::string::npos) {
    ADD_FAILURE() << "no line '" << old_line << "' in the base scenario";
    return yaml;
  }
  yaml.replace(at, old_line.size(), new_line);
  return yaml;
}

std::string scenario_error(const std::string& yaml) {
  return error_text([&] { parse_scenario(yaml, "config/scenarios/test.yaml"); });
}

TEST(Scenario, ParsesWithDefaults) {
  const ScenarioConfig scenario = parse_scenario(kBase, "test.yaml");
  EXPECT_EQ(scenario.source, "test.yaml");
  EXPECT_EQ(scenario.name, "test");
  EXPECT_EQ(scenario.description, "");
  EXPECT_FALSE(scenario.map_file.has_value());
  EXPECT_DOUBLE_EQ(scenario.duration_s, 30.0);
  ASSERT_EQ(scenario.robots.size(), 2U);
  EXPECT_EQ(scenario.robots[1].id, 2U);
  EXPECT_EQ(scenario.robots[1].pose.position, Eigen::Vector2d(0.5, 2.0));
  EXPECT_DOUBLE_EQ(scenario.robots[1].pose.heading, 0.1);
  EXPECT_EQ(scenario.robot_ids(), (std::vector<RobotId>{1, 2}));
  ASSERT_EQ(scenario.route.waypoints.size(), 2U);
  EXPECT_EQ(scenario.route.waypoints[1], Eigen::Vector2d(5.0, 1.5));
  EXPECT_DOUBLE_EQ(scenario.route.speed, 0.3);
  EXPECT_EQ(scenario.goal.position, Eigen::Vector2d(5.0, 1.5));
  EXPECT_DOUBLE_EQ(scenario.goal.tolerance, 0.3);
  EXPECT_DOUBLE_EQ(scenario.formation.lateral_spacing, 0.6);
  EXPECT_DOUBLE_EQ(scenario.formation.longitudinal_spacing, 0.3);
  EXPECT_DOUBLE_EQ(scenario.formation.safety_margin, 0.1);
  EXPECT_EQ(scenario.formation.initial_columns, 2);
  EXPECT_TRUE(scenario.static_obstacles.empty());
  EXPECT_TRUE(scenario.dynamic_obstacles.empty());
}

TEST(Scenario, Obstacles) {
  const ScenarioConfig scenario = parse_scenario(std::string(kBase) + R"(obstacles:
  static:
    - {type: circle, center: [2, 1], radius: 0.2}
    - {type: box, center: [3, 2], size: [0.4, 0.2], yaw: 0.5}
    - {type: box, center: [4, 2], size: [1, 1]}
  dynamic:
    - {id: 7, radius: 0.15, waypoints: [[3, 0], [3, 3], [4, 3]], speed: 0.2, start_s: 2,
       loop: true}
    - {id: 8, radius: 0.1, waypoints: [[1, 0], [2, 0]], speed: 0.1}
)",
                                                 "s");
  ASSERT_EQ(scenario.static_obstacles.size(), 3U);
  const auto& circle = std::get<CircleObstacle>(scenario.static_obstacles[0]);
  EXPECT_EQ(circle.center, Eigen::Vector2d(2.0, 1.0));
  EXPECT_DOUBLE_EQ(circle.radius, 0.2);
  const auto& box = std::get<BoxObstacle>(scenario.static_obstacles[1]);
  EXPECT_EQ(box.center, Eigen::Vector2d(3.0, 2.0));
  EXPECT_EQ(box.size, Eigen::Vector2d(0.4, 0.2));
  EXPECT_DOUBLE_EQ(box.yaw, 0.5);
  EXPECT_DOUBLE_EQ(std::get<BoxObstacle>(scenario.static_obstacles[2]).yaw, 0.0);
  ASSERT_EQ(scenario.dynamic_obstacles.size(), 2U);
  const DynamicObstacle& first = scenario.dynamic_obstacles[0];
  EXPECT_EQ(first.id, 7U);
  EXPECT_DOUBLE_EQ(first.radius, 0.15);
  EXPECT_EQ(first.waypoints.size(), 3U);
  EXPECT_DOUBLE_EQ(first.speed, 0.2);
  EXPECT_DOUBLE_EQ(first.start_s, 2.0);
  EXPECT_TRUE(first.loop);
  EXPECT_DOUBLE_EQ(scenario.dynamic_obstacles[1].start_s, 0.0);
  EXPECT_FALSE(scenario.dynamic_obstacles[1].loop);
}

TEST(Scenario, MapIsResolvedAgainstTheScenarioFile) {
  const ScenarioConfig scenario = load_scenario(data_dir() / "scenario_with_map.yaml");
  ASSERT_TRUE(scenario.map_file.has_value());
  EXPECT_EQ(*scenario.map_file, data_dir() / "tiny_map" / "map.yaml");
  EXPECT_EQ(scenario.description, "Uses the tiny test map.");
}

TEST(Scenario, MapMustExist) {
  EXPECT_EQ(scenario_error(std::string(kBase) + "map: no/such/map.yaml\n"),
            "config/scenarios/test.yaml: map: file does not exist: no/such/map.yaml "
            "(line 12, column 6)");
}

TEST(Scenario, RequiredKeys) {
  EXPECT_EQ(scenario_error(scenario_with("duration_s: 30\n", "")),
            "config/scenarios/test.yaml: duration_s: missing required key (line 1, column 1)");
  EXPECT_EQ(scenario_error(scenario_with("  speed: 0.3\n", "")),
            "config/scenarios/test.yaml: route.speed: missing required key (line 7, column 3)");
  EXPECT_EQ(scenario_error(scenario_with("  position: [5, 1.5]\n", "  tolerance: 0.2\n")),
            "config/scenarios/test.yaml: goal.position: missing required key "
            "(line 10, column 3)");
  EXPECT_EQ(scenario_error(scenario_with("  - {id: 2, pose: [0.5, 2.0, 0.1]}", "  - {id: 2}")),
            "config/scenarios/test.yaml: robots[1].pose: missing required key "
            "(line 5, column 5)");
}

TEST(Scenario, DurationPositive) {
  EXPECT_EQ(scenario_error(scenario_with("duration_s: 30", "duration_s: 0")),
            "config/scenarios/test.yaml: duration_s: must be > 0, got 0 (line 2, column 13)");
}

TEST(Scenario, DuplicateRobotIds) {
  EXPECT_EQ(scenario_error(scenario_with("{id: 2, pose", "{id: 1, pose")),
            "config/scenarios/test.yaml: robots[1].id: duplicate robot id 1 (also robots[0]) "
            "(line 5, column 10)");
}

TEST(Scenario, PoseShape) {
  EXPECT_EQ(scenario_error(scenario_with("[0.5, 2.0, 0.1]", "[0.5, 2.0]")),
            "config/scenarios/test.yaml: robots[1].pose: expected [x, y, theta], got 2 elements "
            "(line 5, column 19)");
  EXPECT_EQ(scenario_error(scenario_with("[0.5, 2.0, 0.1]", "{x: 0.5, y: 2.0}")),
            "config/scenarios/test.yaml: robots[1].pose: expected [x, y, theta], got map "
            "(line 5, column 19)");
  EXPECT_EQ(scenario_error(scenario_with("[0.5, 2.0, 0.1]", "[0.5, 2.0, .nan]")),
            "config/scenarios/test.yaml: robots[1].pose[2]: expected finite number, got '.nan' "
            "(line 5, column 30)");
}

TEST(Scenario, RouteWaypoints) {
  EXPECT_EQ(scenario_error(scenario_with("[[1, 1.5], [5, 1.5]]", "[[1, 1.5]]")),
            "config/scenarios/test.yaml: route.waypoints: must have at least 2 elements, got 1 "
            "(line 7, column 14)");
  EXPECT_EQ(scenario_error(scenario_with("[[1, 1.5], [5, 1.5]]", "[[1, 1.5], [1, 1.5]]")),
            "config/scenarios/test.yaml: route.waypoints[1]: same as the previous waypoint "
            "(line 7, column 25)");
  EXPECT_EQ(scenario_error(scenario_with("[[1, 1.5], [5, 1.5]]", "[[1, 1.5], [5, 1.5, 0]]")),
            "config/scenarios/test.yaml: route.waypoints[1]: expected [x, y], got 3 elements "
            "(line 7, column 25)");
  EXPECT_EQ(scenario_error(scenario_with("  speed: 0.3", "  speed: -0.3")),
            "config/scenarios/test.yaml: route.speed: must be > 0, got -0.3 (line 8, column 10)");
}

TEST(Scenario, GoalTolerancePositive) {
  EXPECT_EQ(scenario_error(
                scenario_with("  position: [5, 1.5]\n", "  position: [5, 1.5]\n  tolerance: 0\n")),
            "config/scenarios/test.yaml: goal.tolerance: must be > 0, got 0 (line 11, column 14)");
}

TEST(Scenario, Formation) {
  EXPECT_EQ(scenario_error(scenario_with("{initial_columns: 2}", "{initial_columns: 3}")),
            "config/scenarios/test.yaml: formation.initial_columns: must be <= the number of "
            "robots (2), got 3 (line 11, column 30)");
  EXPECT_EQ(scenario_error(scenario_with("{initial_columns: 2}", "{initial_columns: 0}")),
            "config/scenarios/test.yaml: formation.initial_columns: must be >= 1, got 0 "
            "(line 11, column 30)");
  EXPECT_EQ(scenario_error(scenario_with("{initial_columns: 2}", "{lateral_spacing: 0}")),
            "config/scenarios/test.yaml: formation.lateral_spacing: must be > 0, got 0 "
            "(line 11, column 30)");
  EXPECT_EQ(scenario_error(scenario_with("{initial_columns: 2}", "{safety_margin: -0.1}")),
            "config/scenarios/test.yaml: formation.safety_margin: must be >= 0, got -0.1 "
            "(line 11, column 28)");
}

TEST(Scenario, InitialColumnsDefaultIsCappedByTheRobotCount) {
  EXPECT_EQ(parse_scenario(scenario_with("formation: {initial_columns: 2}\n", ""), "s")
                .formation.initial_columns,
            2);
  EXPECT_EQ(
      parse_scenario(scenario_with("formation: {initial_columns: 2}\n", "formation: {}\n"), "s")
          .formation.initial_columns,
      2);
}

TEST(Scenario, StaticObstacles) {
  const std::string base(kBase);
  EXPECT_EQ(
      scenario_error(base + "obstacles:\n  static:\n    - {type: triangle, center: [1, 1]}\n"),
      "config/scenarios/test.yaml: obstacles.static[0].type: expected circle or box, got "
      "'triangle' (line 14, column 14)");
  EXPECT_EQ(scenario_error(base + "obstacles:\n  static:\n    - {center: [1, 1], radius: 1}\n"),
            "config/scenarios/test.yaml: obstacles.static[0].type: missing required key "
            "(line 14, column 7)");
  EXPECT_EQ(scenario_error(base + "obstacles:\n  static:\n    - {type: circle, center: [1, 1], "
                                  "radius: 1, size: [1, 1]}\n"),
            "config/scenarios/test.yaml: obstacles.static[0].size: unknown key (expected one of: "
            "type, center, radius) (line 14, column 49)");
  EXPECT_EQ(scenario_error(base + "obstacles:\n  static:\n    - {type: circle, center: [1, 1], "
                                  "radius: 0}\n"),
            "config/scenarios/test.yaml: obstacles.static[0].radius: must be > 0, got 0 "
            "(line 14, column 46)");
  EXPECT_EQ(scenario_error(base + "obstacles:\n  static:\n    - {type: box, center: [1, 1], "
                                  "size: [1, -1]}\n"),
            "config/scenarios/test.yaml: obstacles.static[0].size: must be > 0 in both "
            "dimensions, got [1, -1] (line 14, column 41)");
  EXPECT_EQ(scenario_error(base + "obstacles:\n  statik: []\n"),
            "config/scenarios/test.yaml: obstacles.statik: unknown key (expected one of: "
            "static, dynamic) (line 13, column 3)");
}

TEST(Scenario, DynamicObstacles) {
  const std::string base = std::string(kBase) + "obstacles:\n  dynamic:\n";
  const std::string first = "    - {id: 1, radius: 0.1, waypoints: [[1, 0], [2, 0]], speed: 0.1}\n";
  EXPECT_EQ(scenario_error(base + first + first),
            "config/scenarios/test.yaml: obstacles.dynamic[1].id: duplicate obstacle id 1 (also "
            "obstacles.dynamic[0]) (line 15, column 12)");
  EXPECT_EQ(
      scenario_error(base + "    - {id: 1, radius: 0.1, waypoints: [[1, 0], [2, 0]], speed: 0.1, "
                            "start_s: -1}\n"),
      "config/scenarios/test.yaml: obstacles.dynamic[0].start_s: must be >= 0, got -1 "
      "(line 14, column 78)");
  EXPECT_EQ(scenario_error(base + "    - {id: 1, radius: 0.1, waypoints: [[1, 0]], speed: 0.1}\n"),
            "config/scenarios/test.yaml: obstacles.dynamic[0].waypoints: must have at least 2 "
            "elements, got 1 (line 14, column 39)");
  EXPECT_EQ(
      scenario_error(base + "    - {id: 1, radius: 0.1, waypoints: [[1, 0], [2, 0]], speed: 0}\n"),
      "config/scenarios/test.yaml: obstacles.dynamic[0].speed: must be > 0, got 0 "
      "(line 14, column 64)");
  EXPECT_EQ(scenario_error(base + "    - {id: 1, waypoints: [[1, 0], [2, 0]], speed: 1}\n"),
            "config/scenarios/test.yaml: obstacles.dynamic[0].radius: missing required key "
            "(line 14, column 7)");
}

FleetConfig fleet_of(std::initializer_list<RobotId> ids) {
  FleetConfig fleet;
  fleet.source = "config/fleet.yaml";
  fleet.name = "f";
  for (const RobotId id : ids) {
    RobotConfig robot;
    robot.id = id;
    fleet.robots.push_back(robot);
  }
  return fleet;
}

TEST(Scenario, RobotsMustBeInTheFleet) {
  const ScenarioConfig scenario =
      parse_scenario(scenario_with("{id: 2, pose", "{id: 9, pose"), "config/scenarios/test.yaml");
  EXPECT_EQ(error_text([&] {
              check_scenario_against_fleet(scenario, fleet_of({1, 2, 3, 4, 5, 7}));
            }),
            "config/scenarios/test.yaml: robots[1].id: robot 9 is not in the fleet of "
            "config/fleet.yaml (ids 1-5, 7)");
  EXPECT_NO_THROW(check_scenario_against_fleet(scenario, fleet_of({9, 1})));
  FleetConfig unnamed = fleet_of({1});
  unnamed.source.clear();
  EXPECT_EQ(error_text([&] { check_scenario_against_fleet(scenario, unnamed); }),
            "config/scenarios/test.yaml: robots[1].id: robot 9 is not in the fleet (ids 1)");
}

}  // namespace
}  // namespace react::config
