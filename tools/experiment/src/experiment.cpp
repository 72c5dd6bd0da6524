#include "react/experiment/experiment.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <vector>

#include "react/agent/controller.hpp"
#include "react/config/map.hpp"
#include "react/config/planner_options.hpp"
#include "react/config/vehicle_options.hpp"
#include "react/core/statistics.hpp"
#include "react/manager/formation_manager.hpp"
#include "react/manager/from_config.hpp"
#include "react/manager/route_reference.hpp"
#include "react/planning/planner.hpp"
#include "react/sim/lidar.hpp"
#include "react/sim/map.hpp"
#include "react/sim/metrics.hpp"
#include "react/sim/scripted_obstacles.hpp"
#include "react/vehicle/bicycle_model.hpp"

namespace react::experiment {
namespace {

constexpr double kRobotMask = 0.05;  // scan points this close to another robot's body are its [m]

TimeNs period_of(double rate_hz) { return from_seconds(1.0 / rate_hz); }

Eigen::Vector2d rotate(double heading, const Eigen::Vector2d& v) {
  const double c = std::cos(heading);
  const double s = std::sin(heading);
  return {c * v.x() - s * v.y(), s * v.x() + c * v.y()};
}

// One robot: its planner (20 Hz), controller (50 Hz) and simulated body.
struct Robot {
  RobotId id = 0;
  vehicle::VehicleState state;
  std::unique_ptr<planning::RobotPlanner> planner;
  std::unique_ptr<agent::Controller> controller;
  PlannedTrajectory trajectory;  // the chosen one (what it broadcasts)
  vehicle::VehicleCommand command;
  std::vector<Eigen::Vector2d> scan_points;
  bool seed_pending = false;  // plan from the formation's seed path next cycle
};

// The flat outputs' derivatives at the robot's state: v along the heading, a = v' t + v^2 kappa n.
void flat_state(const vehicle::VehicleState& s, double wheelbase, Eigen::Vector2d& v,
                Eigen::Vector2d& a) {
  const Eigen::Vector2d t(std::cos(s.pose.heading), std::sin(s.pose.heading));
  const Eigen::Vector2d n(-t.y(), t.x());
  const double kappa = std::tan(s.steering) / wheelbase;
  v = s.speed * t;
  a = s.acceleration * t + s.speed * s.speed * kappa * n;
}

}  // namespace

Result<ExperimentResult> run_experiment(const config::ScenarioConfig& scenario,
                                        const ExperimentOptions& options) {
  const vehicle::VehicleOptions vehicle = config::vehicle_options(options.vehicle);
  const double wheelbase = vehicle.wheelbase;

  // The world: the map with the static obstacles burned in, the scripted obstacles.
  OccupancyGrid grid;
  if (scenario.map_file) {
    try {
      Result<OccupancyGrid> loaded =
          sim::load_occupancy_grid(config::load_map_metadata(*scenario.map_file));
      if (!loaded.ok()) return Error{loaded.error().message};
      grid = std::move(loaded).value();
    } catch (const std::exception& e) {
      return Error{e.what()};
    }
  } else {
    Eigen::Vector2d lo = scenario.route.waypoints.front();
    Eigen::Vector2d hi = lo;
    for (const Eigen::Vector2d& p : scenario.route.waypoints) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    Result<OccupancyGrid> free = sim::make_free_grid(lo.array() - 5.0, hi.array() + 5.0, 0.05);
    if (!free.ok()) return Error{free.error().message};
    grid = std::move(free).value();
  }
  sim::rasterize(grid, scenario.static_obstacles);
  Result<sim::ScriptedObstacles> scripted =
      sim::ScriptedObstacles::create(scenario.dynamic_obstacles, 0);
  if (!scripted.ok()) return Error{scripted.error().message};
  Result<sim::Lidar2D> lidar_created = sim::Lidar2D::create();
  if (!lidar_created.ok()) return Error{lidar_created.error().message};
  sim::Lidar2D lidar = std::move(lidar_created).value();

  // The manager.
  const manager::ManagerSetup setup = manager::setup_from_scenario(scenario);
  Result<manager::RouteReference> route =
      manager::RouteReference::create(setup.route, setup.speed, 0);
  if (!route.ok()) return Error{route.error().message};
  Result<manager::FormationManager> manager_created =
      manager::FormationManager::create(setup.options, *route, setup.robots);
  if (!manager_created.ok()) return Error{manager_created.error().message};
  manager::FormationManager formation_manager = std::move(manager_created).value();

  // The robots.
  std::vector<Robot> robots;
  for (const config::ScenarioRobot& r : scenario.robots) {
    Robot robot;
    robot.id = r.id;
    robot.state.pose = r.pose;
    planning::RobotPlannerOptions planner =
        config::robot_planner_options(options.planner, options.vehicle, r.id);
    planner.solver.time_cap_s = 10.0;  // deterministic: iterations end the solve
    try {
      robot.planner = std::make_unique<planning::RobotPlanner>(planner);
    } catch (const std::exception& e) {
      return Error{std::string("robot ") + std::to_string(r.id) + ": " + e.what()};
    }
    Result<agent::Controller> controller = agent::Controller::create(vehicle);
    if (!controller.ok()) return Error{controller.error().message};
    robot.controller = std::make_unique<agent::Controller>(std::move(controller).value());
    robots.push_back(std::move(robot));
  }
  const double horizon = options.planner.horizon.duration_s;

  Result<vehicle::BicycleModel> bicycle = vehicle::BicycleModel::create(vehicle);
  if (!bicycle.ok()) return Error{bicycle.error().message};

  sim::MetricsOptions metrics_options;
  metrics_options.vehicle = vehicle;
  sim::GroundTruthMetrics metrics(metrics_options, &grid, scenario.static_obstacles);

  ExperimentResult result;
  std::vector<double> plan_ms;
  std::optional<Formation> formation;
  std::map<RobotId, std::size_t> slot_of;  // robot id -> index in formation->slots
  Eigen::Matrix2Xd offsets;
  std::vector<RobotState> states(robots.size());
  std::vector<PlannedTrajectory> others;
  std::vector<const PlannedTrajectory*> by_slot;
  const double duration = options.max_duration_s > 0.0
                              ? std::min(options.max_duration_s, scenario.duration_s)
                              : scenario.duration_s;
  const TimeNs end = from_seconds(duration);
  const TimeNs step = from_seconds(options.sim_step_s);
  const TimeNs control_period = period_of(options.control_rate_hz);
  const TimeNs plan_period = period_of(options.planner.rate_hz);
  const TimeNs manager_period = period_of(options.manager_rate_hz);
  const TimeNs scan_period = period_of(options.scan_rate_hz);
  std::optional<TimeNs> goal_time;

  for (TimeNs now = 0; now <= end; now += step) {
    for (std::size_t i = 0; i < robots.size(); ++i) {
      states[i].robot_id = robots[i].id;
      states[i].stamp = now;
      vehicle::assign_to(robots[i].state, states[i]);
    }
    const TrackedObstacles obstacles = scripted->at(now);

    // Manager.
    if (now % manager_period == 0) {
      std::map<RobotId, Eigen::Vector2d> positions;
      for (const Robot& r : robots) positions[r.id] = r.state.pose.position;
      Result<manager::ManagerDecision> decision =
          formation_manager.update(now, positions, &grid, &obstacles);
      if (!decision.ok())
        return Error{"manager at t = " + std::to_string(to_seconds(now)) +
                     " s: " + decision.error().message};
      if (decision->publish) {
        if (formation) ++result.formation_changes;
        formation = decision->formation;
        slot_of.clear();
        offsets.resize(2, static_cast<Eigen::Index>(formation->slots.size()));
        std::vector<RobotId> ids;
        for (std::size_t k = 0; k < formation->slots.size(); ++k) {
          slot_of[formation->slots[k].robot_id] = k;
          offsets.col(static_cast<Eigen::Index>(k)) = formation->slots[k].offset;
          ids.push_back(formation->slots[k].robot_id);
        }
        if (Result<bool> set = metrics.set_desired_formation(ids, offsets); !set.ok()) {
          return Error{set.error().message};
        }
        for (Robot& r : robots) r.seed_pending = true;
      }
    }

    // LiDAR.
    if (now % scan_period == 0) {
      sim::ScanScene scene;
      scene.grid = &grid;
      scene.discs = sim::discs_of(obstacles);
      for (const Robot& r : robots) {
        scene.robots.push_back({r.id, vehicle::footprint_at(r.state.pose, vehicle)});
      }
      for (Robot& r : robots) {
        r.scan_points = sim::scan_points(lidar.scan(r.id, r.state.pose, now, scene));
        // Returns from other robots' bodies are theirs: P_inter and the safety check handle the
        // robots through their broadcast plans, so as static points they would count twice (the
        // AEB masks them the same way).
        std::erase_if(r.scan_points, [&](const Eigen::Vector2d& q) {
          for (const sim::RobotBody& body : scene.robots) {
            if (body.id != r.id && vehicle::signed_distance(body.box, q) < kRobotMask) return true;
          }
          return false;
        });
      }
    }

    // Planners (each against the others' plans of the last cycle, as over DDS).
    if (now % plan_period == 0 && formation) {
      std::vector<PlannedTrajectory> chosen(robots.size());
      for (std::size_t i = 0; i < robots.size(); ++i) {
        Robot& r = robots[i];
        others.clear();
        by_slot.assign(formation->slots.size(), nullptr);
        for (std::size_t u = 0; u < robots.size(); ++u) {
          if (u == i || robots[u].trajectory.pieces.empty()) continue;
          others.push_back(robots[u].trajectory);
        }
        for (std::size_t u = 0; u < robots.size(); ++u) {
          if (u == i || robots[u].trajectory.pieces.empty()) continue;
          by_slot[slot_of.at(robots[u].id)] = &robots[u].trajectory;
        }
        const std::size_t slot = slot_of.at(r.id);
        const TimeNs goal_time_ns = now + from_seconds(horizon);
        const Pose2 centre = route->pose_at(goal_time_ns);
        planning::PlannerInput input;
        input.now = now;
        input.position = r.state.pose.position;
        flat_state(r.state, wheelbase, input.velocity, input.acceleration);
        input.goal_position =
            centre.position + rotate(centre.heading, formation->slots[slot].offset);
        input.goal_velocity = route->velocity_at(goal_time_ns);
        input.others = &others;
        input.static_points = &r.scan_points;
        input.obstacles = &obstacles.obstacles;
        input.obstacles_stamp = obstacles.stamp;
        input.formation_offsets = &offsets;
        input.formation_index = static_cast<int>(slot);
        input.formation_trajectories = by_slot;
        if (r.seed_pending) {
          for (const SeedPath& seed : formation->seed_paths) {
            if (seed.robot_id == r.id && seed.waypoints.size() > 1) {
              input.seed_path = &seed.waypoints;
              input.seed_step_s = formation->seed_step;
            }
          }
          r.seed_pending = false;
        }
        const auto start = std::chrono::steady_clock::now();
        Result<planning::PlannerOutput> out = r.planner->plan(input);
        plan_ms.push_back(
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
                .count());
        if (!out.ok()) {
          return Error{"robot " + std::to_string(r.id) +
                       " at t = " + std::to_string(to_seconds(now)) + " s: " + out.error().message};
        }
        ++result.planning_cycles;
        if (out->plan.outcome != planning::PlanOutcome::kOptimized) ++result.safety_fallbacks;
        chosen[i] = out->plan.trajectory;
      }
      for (std::size_t i = 0; i < robots.size(); ++i) robots[i].trajectory = std::move(chosen[i]);
    }

    // Controllers.
    if (now % control_period == 0) {
      for (std::size_t i = 0; i < robots.size(); ++i) {
        Robot& r = robots[i];
        agent::ControlInputs inputs;
        inputs.now = now;
        inputs.state = r.state;
        inputs.trajectory = r.trajectory.pieces.empty() ? nullptr : &r.trajectory;
        inputs.scan_points = r.scan_points;
        inputs.obstacles = obstacles.obstacles;
        inputs.obstacles_stamp = obstacles.stamp;
        inputs.robots = states;
        inputs.self_id = r.id;
        const agent::ControlOutput out = r.controller->step(inputs);
        if (out.aeb.engaged) ++result.aeb_triggers;
        r.command.speed = out.command.speed;
        r.command.steering = out.command.steering;
        r.command.emergency_stop = out.aeb.command.emergency_stop;
      }
    }

    metrics.add_step(now, states, obstacles);

    // Goal: the virtual centre at the goal and every robot within the tolerance of its slot.
    if (!goal_time && formation) {
      const Pose2 centre = route->pose_at(now);
      bool reached = (centre.position - scenario.goal.position).norm() <= scenario.goal.tolerance;
      for (const Robot& r : robots) {
        const Eigen::Vector2d slot =
            centre.position + rotate(centre.heading, formation->slots[slot_of.at(r.id)].offset);
        reached = reached && (r.state.pose.position - slot).norm() <= scenario.goal.tolerance;
      }
      if (reached) goal_time = now;
    }
    result.simulated_s = to_seconds(now);
    if (goal_time && now >= *goal_time + from_seconds(options.settle_s)) break;

    // Bodies.
    for (Robot& r : robots) {
      Result<vehicle::VehicleState> next = bicycle->step(r.state, r.command, options.sim_step_s);
      if (!next.ok()) return Error{"robot " + std::to_string(r.id) + ": " + next.error().message};
      r.state = *next;
    }
  }

  const sim::MetricsSummary& summary = metrics.summary();
  result.max_formation_error = summary.max_formation_error;
  result.mean_formation_error = summary.mean_formation_error;
  result.min_robot_distance = summary.min_robot_distance;
  result.min_obstacle_clearance = summary.min_obstacle_clearance;
  result.collisions = summary.collisions;
  result.goal_reached = goal_time.has_value();
  result.time_to_goal_s = goal_time ? to_seconds(*goal_time) : result.simulated_s;
  result.plan_ms.median = percentile(plan_ms, 0.5);
  result.plan_ms.p99 = percentile(plan_ms, 0.99);
  return result;
}

std::string to_json(const ExperimentResult& r) {
  const auto finite_or_null = [](double v) {
    return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
  };
  const nlohmann::json j = {{"max_formation_error", r.max_formation_error},
                            {"mean_formation_error", r.mean_formation_error},
                            {"min_robot_distance", finite_or_null(r.min_robot_distance)},
                            {"min_obstacle_clearance", finite_or_null(r.min_obstacle_clearance)},
                            {"collisions", r.collisions},
                            {"goal_reached", r.goal_reached},
                            {"time_to_goal_s", r.time_to_goal_s},
                            {"formation_changes", r.formation_changes},
                            {"assignment_conflicts", r.assignment_conflicts},
                            {"aeb_triggers", r.aeb_triggers},
                            {"plan_ms", {{"median", r.plan_ms.median}, {"p99", r.plan_ms.p99}}},
                            {"simulated_s", r.simulated_s},
                            {"planning_cycles", r.planning_cycles},
                            {"safety_fallbacks", r.safety_fallbacks}};
  return j.dump(2);
}

}  // namespace react::experiment
