#include "react/experiment/generator.hpp"

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "react/formation/interlaced.hpp"

namespace react::experiment {
namespace {

constexpr std::array kFamilies = {Family::kField,      Family::kNarrowing, Family::kCrossing,
                                  Family::kOvertaking, Family::kHeadOn,    Family::kMixed};
// Their names, in the enum's order.
constexpr std::array<std::string_view, kFamilies.size()> kNames = {
    "field", "narrowing", "crossing", "overtaking", "head_on", "mixed"};

// The scene's fixed dimensions [m].
constexpr double kLaneHalfWidth = 0.5;  // the free lane: one column and d_thr_obs to spare
constexpr double kWallThickness = 0.2;
constexpr double kStartClearance = 0.6;  // obstacles keep this far from every start pose
constexpr double kGoalClearance = 0.8;   // and from the goal formation's extent
constexpr double kSpacingLateral = 0.6;  // the scenarios' formation spacing
constexpr double kSpacingLongitudinal = 0.3;
constexpr int kMaxColumns = 3;
constexpr int kMaxTries = 400;  // draws per obstacle before the scene has one fewer

class Draw {
 public:
  explicit Draw(std::uint64_t seed) : generator_(seed) {}
  double uniform(double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(generator_);
  }
  int integer(int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(generator_); }
  double normal(double sigma) {
    return sigma * std::normal_distribution<double>(0.0, 1.0)(generator_);
  }
  bool coin() { return integer(0, 1) == 1; }

 private:
  std::mt19937_64 generator_;
};

// The bounding radius of a static obstacle round its centre.
double bounding_radius(const config::StaticObstacle& obstacle) {
  if (const auto* circle = std::get_if<config::CircleObstacle>(&obstacle)) return circle->radius;
  return 0.5 * std::get<config::BoxObstacle>(obstacle).size.norm();
}

Eigen::Vector2d center_of(const config::StaticObstacle& obstacle) {
  return std::visit([](const auto& o) { return o.center; }, obstacle);
}

double distance_to_segment(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                           const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double t = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
  return (p - (a + t * ab)).norm();
}

double distance_to_polyline(const Eigen::Vector2d& p, const std::vector<Eigen::Vector2d>& line) {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k + 1 < line.size(); ++k)
    best = std::min(best, distance_to_segment(p, line[k], line[k + 1]));
  return best;
}

// What every family shares: the fleet, the route, the walls.
struct Scene {
  config::ScenarioConfig scenario;
  double length = 0.0;                // route length D [m], from (0, 0) to (D, 0)
  double width = 0.0;                 // between the walls' inner faces [m]
  double front = 0.0;                 // x of the start formation's front row [m]
  double back = 0.0;                  // x of its back row [m]
  double goal_extent = 0;             // radius round the goal the formation may take [m]
  std::vector<Eigen::Vector2d> lane;  // the free lane's centre line
};

Scene base_scene(Draw& draw, int robots, double min_width, double max_width) {
  Scene scene;
  config::ScenarioConfig& s = scene.scenario;
  s.formation.lateral_spacing = kSpacingLateral;
  s.formation.longitudinal_spacing = kSpacingLongitudinal;
  s.formation.safety_margin = 0.1;
  s.formation.initial_columns = std::min(kMaxColumns, robots);
  formation::InterlacedOptions interlaced;
  interlaced.lateral_spacing = kSpacingLateral;
  interlaced.longitudinal_spacing = kSpacingLongitudinal;
  const formation::InterlacedLayout layout = formation::InterlacedGenerator(interlaced)
                                                 .layout(robots, s.formation.initial_columns)
                                                 .value();
  // Start poses: the slots of the formation at the route's start, perturbed.
  const double position_sigma = draw.uniform(0.0, 0.08);
  const double heading_sigma = draw.uniform(0.0, 0.12);
  for (std::size_t k = 0; k < layout.slots.size(); ++k) {
    config::ScenarioRobot robot;
    robot.id = static_cast<RobotId>(k + 1);
    robot.pose.position = layout.slots[k].offset +
                          Eigen::Vector2d(draw.normal(position_sigma), draw.normal(position_sigma));
    robot.pose.heading = draw.normal(heading_sigma);
    s.robots.push_back(robot);
  }
  scene.front = layout.length / 2.0;
  scene.back = -layout.length / 2.0;
  scene.goal_extent = 0.5 * std::hypot(layout.length, layout.span) + kGoalClearance;
  scene.length = draw.uniform(6.0, 9.0);
  scene.width = draw.uniform(min_width, max_width);
  s.route.waypoints = {Eigen::Vector2d(0.0, 0.0), Eigen::Vector2d(scene.length, 0.0)};
  s.route.speed = draw.uniform(0.2, 0.35);
  s.goal.position = Eigen::Vector2d(scene.length, 0.0);
  s.goal.tolerance = 0.3;
  s.duration_s = 2.0 * scene.length / s.route.speed + 20.0;
  // The walls: long boxes along the route, beyond the start formation and the goal.
  const double x0 = scene.back - 3.0;
  const double x1 = scene.length + 3.0;
  for (const double side : {1.0, -1.0}) {
    config::BoxObstacle wall;
    wall.center = Eigen::Vector2d(0.5 * (x0 + x1), side * (scene.width + kWallThickness) / 2.0);
    wall.size = Eigen::Vector2d(x1 - x0, kWallThickness);
    s.static_obstacles.emplace_back(wall);
  }
  scene.lane = {Eigen::Vector2d(scene.back, 0.0), Eigen::Vector2d(scene.front + 0.5, 0.0)};
  return scene;
}

// Whether a static obstacle may go there: off the lane, the start poses and the goal area,
// inside the walls.
bool free_for_obstacle(const Scene& scene, const config::StaticObstacle& obstacle) {
  const Eigen::Vector2d c = center_of(obstacle);
  const double r = bounding_radius(obstacle);
  if (distance_to_polyline(c, scene.lane) < kLaneHalfWidth + r) return false;
  if ((c - scene.scenario.goal.position).norm() < scene.goal_extent + r) return false;
  for (const config::ScenarioRobot& robot : scene.scenario.robots) {
    if ((c - robot.pose.position).norm() < kStartClearance + r) return false;
  }
  return std::abs(c.y()) + r < scene.width / 2.0 + kWallThickness;
}

// The free lane: from the start formation through a few points off the route to the goal.
void wiggle_lane(Draw& draw, Scene& scene) {
  const int bends = draw.integer(1, 3);
  const double from = scene.front + 0.5;
  const double to = scene.length - scene.goal_extent;
  const double max_offset = std::max(0.0, scene.width / 2.0 - kLaneHalfWidth - 0.2);
  for (int k = 1; k <= bends; ++k) {
    const double x = from + (to - from) * k / (bends + 1);
    scene.lane.emplace_back(x, draw.uniform(-std::min(1.0, max_offset), std::min(1.0, max_offset)));
  }
  scene.lane.emplace_back(to, 0.0);
  scene.lane.push_back(scene.scenario.goal.position);
}

// A circle or a box (any yaw) at c.
config::StaticObstacle random_obstacle(Draw& draw, const Eigen::Vector2d& c) {
  if (draw.coin()) return config::CircleObstacle{c, draw.uniform(0.1, 0.35)};
  const Eigen::Vector2d size(draw.uniform(0.2, 0.8), draw.uniform(0.2, 0.8));
  return config::BoxObstacle{c, size, draw.uniform(-std::numbers::pi, std::numbers::pi)};
}

void add_field(Draw& draw, Scene& scene, int count) {
  const double x_min = scene.front + 0.3;
  const double x_max = scene.length - 0.5;
  for (int n = 0; n < count; ++n) {
    for (int attempt = 0; attempt < kMaxTries; ++attempt) {
      const Eigen::Vector2d c(draw.uniform(x_min, x_max),
                              draw.uniform(-scene.width / 2.0, scene.width / 2.0));
      const config::StaticObstacle obstacle = random_obstacle(draw, c);
      if (free_for_obstacle(scene, obstacle)) {
        scene.scenario.static_obstacles.push_back(obstacle);
        break;
      }
    }
  }
}

void add_narrowings(Draw& draw, Scene& scene) {
  const int count = draw.integer(1, 2);
  double x = scene.front + draw.uniform(1.0, 2.0);
  const double x_end = scene.length - scene.goal_extent;
  for (int n = 0; n < count; ++n) {
    const double length = draw.uniform(0.8, 2.5);
    if (x + length > x_end) break;
    const double width = draw.uniform(2.0 * kLaneHalfWidth - 0.1, 1.9);
    const double slack = std::max(0.0, std::min(0.3, width / 2.0 - 0.45));
    const double center = draw.uniform(-slack, slack);
    const double left_edge = center + width / 2.0;
    const double right_edge = center - width / 2.0;
    const double wall = scene.width / 2.0 + kWallThickness;
    config::BoxObstacle left{Eigen::Vector2d(x + length / 2.0, 0.5 * (left_edge + wall)),
                             Eigen::Vector2d(length, wall - left_edge), 0.0};
    config::BoxObstacle right{Eigen::Vector2d(x + length / 2.0, 0.5 * (right_edge - wall)),
                              Eigen::Vector2d(length, wall + right_edge), 0.0};
    scene.scenario.static_obstacles.emplace_back(left);
    scene.scenario.static_obstacles.emplace_back(right);
    x += length + draw.uniform(1.5, 3.0);
  }
}

// The time the formation's virtual centre reaches x (the reference leaves x = 0 at t = 0).
double reference_time_at(const Scene& scene, double x) { return x / scene.scenario.route.speed; }

config::DynamicObstacle moving_obstacle(Draw& draw) {
  config::DynamicObstacle obstacle;
  obstacle.id = 1;
  obstacle.radius = draw.uniform(0.1, 0.2);
  return obstacle;
}

void add_crossing(Draw& draw, Scene& scene) {
  config::DynamicObstacle o = moving_obstacle(draw);
  o.speed = draw.uniform(0.1, 0.35);
  const double x_cross = draw.uniform(2.0, scene.length - 1.0);
  const double angle = draw.uniform(std::numbers::pi / 4.0, 3.0 * std::numbers::pi / 4.0);
  const double side = draw.coin() ? 1.0 : -1.0;
  const Eigen::Vector2d direction(std::cos(angle), -side * std::sin(angle));
  const double reach = (scene.width / 2.0 - o.radius - 0.05) / std::sin(angle);
  const Eigen::Vector2d at(x_cross, 0.0);
  o.waypoints = {at - reach * direction, at + reach * direction};
  // It crosses the route when the virtual centre is `lead` short of the crossing (negative:
  // past it), so that it meets the front, the middle or the back of the formation.
  const double lead = draw.uniform(-2.0, 3.0);
  o.start_s = std::max(0.0, reference_time_at(scene, x_cross - lead) - reach / o.speed);
  scene.scenario.dynamic_obstacles.push_back(o);
}

void add_overtaking(Draw& draw, Scene& scene) {
  config::DynamicObstacle o = moving_obstacle(draw);
  o.speed = scene.scenario.route.speed * draw.uniform(0.25, 0.5);
  const double y = draw.uniform(-0.6, 0.6);
  o.waypoints = {Eigen::Vector2d(scene.front + draw.uniform(0.8, 2.0), y),
                 Eigen::Vector2d(scene.length + 6.0, y)};
  scene.scenario.dynamic_obstacles.push_back(o);
}

void add_head_on(Draw& draw, Scene& scene) {
  config::DynamicObstacle o = moving_obstacle(draw);
  o.speed = draw.uniform(0.1, 0.3);
  const double y = draw.uniform(-0.7, 0.7);
  o.waypoints = {Eigen::Vector2d(scene.length + 1.0, y), Eigen::Vector2d(scene.back - 3.0, y)};
  o.start_s = draw.uniform(0.0, 5.0);
  scene.scenario.dynamic_obstacles.push_back(o);
}

SensingOptions draw_sensing(Draw& draw) {
  SensingOptions s;
  s.pose_sigma_m = draw.uniform(0.0, 0.01);
  s.heading_sigma_rad = draw.uniform(0.0, 0.01);
  s.state_delay_s = draw.uniform(0.0, 0.04);
  s.scan_noise_m = draw.uniform(0.0, 0.01);
  s.scan_dropout = draw.uniform(0.0, 0.05);
  s.track_lag_s = draw.uniform(0.0, 0.1);
  s.seed = static_cast<std::uint64_t>(draw.integer(0, std::numeric_limits<int>::max()));
  return s;
}

}  // namespace

std::span<const Family> all_families() { return kFamilies; }

std::string_view name_of(Family family) { return kNames[static_cast<std::size_t>(family)]; }

std::optional<Family> family_named(std::string_view name) {
  for (const Family family : kFamilies) {
    if (name_of(family) == name) return family;
  }
  return std::nullopt;
}

std::string family_names() {
  std::string names;
  for (const Family family : kFamilies) {
    if (!names.empty()) names += ", ";
    names += name_of(family);
  }
  return names;
}

Result<bool> validate(const FleetSize& fleet) {
  if (fleet.min < 1 || fleet.max < fleet.min || fleet.max > 64) {
    return Error{"fleet size " + std::to_string(fleet.min) + ".." + std::to_string(fleet.max) +
                 ": want N or MIN..MAX with 1 <= MIN <= MAX <= 64"};
  }
  return true;
}

Result<GeneratedRun> generate(Family family, std::uint64_t seed, const FleetSize& fleet) {
  if (Result<bool> valid = validate(fleet); !valid.ok()) return valid.error();
  Draw draw(seed);
  const int robots = draw.integer(fleet.min, fleet.max);
  const bool dynamic =
      family == Family::kCrossing || family == Family::kOvertaking || family == Family::kHeadOn;
  Scene scene = dynamic ? base_scene(draw, robots, 4.0, 6.0) : base_scene(draw, robots, 3.0, 5.0);
  switch (family) {
    case Family::kField:
      wiggle_lane(draw, scene);
      add_field(draw, scene, draw.integer(4, 14));
      break;
    case Family::kNarrowing:
      add_narrowings(draw, scene);
      break;
    case Family::kCrossing:
      add_crossing(draw, scene);
      break;
    case Family::kOvertaking:
      add_overtaking(draw, scene);
      break;
    case Family::kHeadOn:
      add_head_on(draw, scene);
      break;
    case Family::kMixed: {
      wiggle_lane(draw, scene);
      add_field(draw, scene, draw.integer(2, 6));
      const int kind = draw.integer(0, 2);
      if (kind == 0) add_crossing(draw, scene);
      if (kind == 1) add_overtaking(draw, scene);
      if (kind == 2) add_head_on(draw, scene);
      break;
    }
  }
  GeneratedRun run;
  run.scenario = std::move(scene.scenario);
  run.scenario.name = std::string(name_of(family)) + "-" + std::to_string(seed);
  run.scenario.source =
      "generated " + std::string(name_of(family)) + " seed " + std::to_string(seed);
  run.scenario.description = "generated by react_experiment (family " +
                             std::string(name_of(family)) + ", seed " + std::to_string(seed) + ")";
  run.sensing = draw_sensing(draw);
  run.reference_time_s = scene.length / run.scenario.route.speed;
  return run;
}

}  // namespace react::experiment
