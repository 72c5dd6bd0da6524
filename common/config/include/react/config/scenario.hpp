#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "react/config/fleet.hpp"
#include "react/core/geometry.hpp"
#include "react/core/ids.hpp"

// An experiment: where the robots start, where the formation goes, and what is in the way
// (config/scenarios/NAME.yaml; reference in docs/configuration.md). All coordinates are in the
// world (map) frame, in metres and radians.
namespace react::config {

// One robot taking part (scenario robots[]).
struct ScenarioRobot {
  RobotId id = 0;  // id: required, unique in the scenario, must be in the fleet
  Pose2 pose;      // pose [x, y, theta]: required; start pose of the rear-axle centre

  bool operator==(const ScenarioRobot&) const = default;
};

// The reference path of the formation's virtual centre (scenario route).
struct RouteConfig {
  std::vector<Eigen::Vector2d> waypoints;  // waypoints [[x, y], ...]: required, >= 2, no two
                                           //   consecutive ones equal
  double speed = 0.0;                      // speed [m/s]: required, > 0

  bool operator==(const RouteConfig&) const = default;
};

// When the run counts as arrived (scenario goal).
struct GoalConfig {
  Eigen::Vector2d position = Eigen::Vector2d::Zero();  // position [x, y]: required
  double tolerance = 0.3;  // tolerance [m] around it for the virtual centre, > 0; default 0.3

  bool operator==(const GoalConfig&) const = default;
};

// The formation the manager starts with and its spacing (scenario formation, optional).
struct FormationConfig {
  double lateral_spacing = 0.6;       // lateral_spacing between columns [m], > 0; default 0.6
  double longitudinal_spacing = 0.3;  // longitudinal_spacing between consecutive (interlaced)
                                      //   rows [m], > 0; default 0.3
  double safety_margin = 0.1;         // safety_margin [m] added to the robot size when fitting
                                      //   columns into the navigable width, >= 0; default 0.1
  int initial_columns = 3;  // initial_columns, >= 1 and <= the number of robots; default 3
                            //   (or the number of robots if fewer)

  bool operator==(const FormationConfig&) const = default;
};

// A static disc (obstacles.static[] with type: circle).
struct CircleObstacle {
  Eigen::Vector2d center = Eigen::Vector2d::Zero();  // center [x, y]: required
  double radius = 0.0;                               // radius [m]: required, > 0

  bool operator==(const CircleObstacle&) const = default;
};

// A static rectangle (obstacles.static[] with type: box).
struct BoxObstacle {
  Eigen::Vector2d center = Eigen::Vector2d::Zero();  // center [x, y]: required
  Eigen::Vector2d size = Eigen::Vector2d::Zero();    // size [w, h] [m] along its own x, y:
                                                     //   required, both > 0
  double yaw = 0.0;                                  // yaw [rad]; default 0

  bool operator==(const BoxObstacle&) const = default;
};

using StaticObstacle = std::variant<CircleObstacle, BoxObstacle>;

// A scripted moving disc (obstacles.dynamic[]). It waits at its first waypoint until start_s,
// then moves along the waypoints at constant speed; at the end it stops, or with loop it goes on
// to the first waypoint and round again.
struct DynamicObstacle {
  std::uint32_t id = 0;                    // id: required, unique among dynamic obstacles
  double radius = 0.0;                     // radius [m]: required, > 0
  std::vector<Eigen::Vector2d> waypoints;  // waypoints [[x, y], ...]: required, >= 2, no two
                                           //   consecutive ones equal
  double speed = 0.0;                      // speed [m/s]: required, > 0
  double start_s = 0.0;                    // start_s [s] after the scenario start, >= 0;
                                           //   default 0
  bool loop = false;                       // loop; default false

  bool operator==(const DynamicObstacle&) const = default;
};

// config/scenarios/NAME.yaml.
struct ScenarioConfig {
  std::string source;       // file it was loaded from (for messages); not a key
  std::string name;         // name: required, non-empty
  std::string description;  // description; default empty
  std::optional<std::filesystem::path> map_file;  // map: path of a map.yaml, resolved against
                                                  //   the scenario's directory, must exist;
                                                  //   default none (open space)
  double duration_s = 0.0;            // duration_s: time limit of the run [s], required, > 0
  std::vector<ScenarioRobot> robots;  // robots: required, 1..256 entries
  RouteConfig route;                  // route: required
  GoalConfig goal;                    // goal: required
  FormationConfig formation;          // formation: optional
  std::vector<StaticObstacle> static_obstacles;    // obstacles.static; default none
  std::vector<DynamicObstacle> dynamic_obstacles;  // obstacles.dynamic; default none

  // The robot ids in file order.
  std::vector<RobotId> robot_ids() const;

  // Compares every field, `source` included.
  bool operator==(const ScenarioConfig&) const = default;
};

// Reads and validates a scenario file. Throws ConfigError.
ScenarioConfig load_scenario(const std::filesystem::path& file);
// The same from text (the map is resolved against the current directory); `source_name` names
// it in errors. Throws ConfigError.
ScenarioConfig parse_scenario(std::string_view yaml, std::string_view source_name);

// Throws ConfigError (naming the scenario's file and robots[i].id) if a robot of the scenario is
// not in the fleet.
void check_scenario_against_fleet(const ScenarioConfig& scenario, const FleetConfig& fleet);

}  // namespace react::config
