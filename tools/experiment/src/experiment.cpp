#include "react/experiment/experiment.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <memory>
#include <optional>
#include <random>
#include <vector>

#include "react/agent/controller.hpp"
#include "react/agent/formation_planner.hpp"
#include "react/agent/perception.hpp"
#include "react/config/map.hpp"
#include "react/config/planner_options.hpp"
#include "react/config/vehicle_options.hpp"
#include "react/core/statistics.hpp"
#include "react/formation/moving_formation.hpp"
#include "react/formation/route_reference.hpp"
#include "react/manager/formation_manager.hpp"
#include "react/manager/from_config.hpp"
#include "react/sim/lidar.hpp"
#include "react/sim/map.hpp"
#include "react/sim/metrics.hpp"
#include "react/sim/run_recorder.hpp"
#include "react/sim/scripted_obstacles.hpp"
#include "react/vehicle/bicycle_model.hpp"

namespace react::experiment {
namespace {

TimeNs period_of(double rate_hz) { return from_seconds(1.0 / rate_hz); }

// One robot: its planner (20 Hz), controller (50 Hz) and simulated body.
struct Robot {
  RobotId id = 0;
  vehicle::VehicleState state;
  std::unique_ptr<agent::FormationPlanner> planner;
  std::unique_ptr<agent::Controller> controller;
  PlannedTrajectory trajectory;  // the chosen one (what it follows)
  // What it sends; the others see its last_sent().
  std::optional<planning::PlanPublication> publication;
  vehicle::VehicleCommand command;
  std::vector<Eigen::Vector2d> scan_points;
  bool aeb = false;  // the AEB is braking
};

}  // namespace

Result<config::ScenarioConfig> perturb_starts(const config::ScenarioConfig& scenario,
                                              const StartPerturbation& perturbation) {
  const auto valid = [](double sigma) { return std::isfinite(sigma) && sigma >= 0.0; };
  if (!valid(perturbation.position_sigma_m) || !valid(perturbation.heading_sigma_rad)) {
    return Error{"start perturbation: the sigmas must be finite and >= 0, got position " +
                 std::to_string(perturbation.position_sigma_m) + " m, heading " +
                 std::to_string(perturbation.heading_sigma_rad) + " rad"};
  }
  config::ScenarioConfig perturbed = scenario;
  std::mt19937_64 generator(perturbation.seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  for (config::ScenarioRobot& robot : perturbed.robots) {
    const double dx = normal(generator);
    const double dy = normal(generator);
    const double dheading = normal(generator);
    robot.pose.position += perturbation.position_sigma_m * Eigen::Vector2d(dx, dy);
    robot.pose.heading += perturbation.heading_sigma_rad * dheading;
  }
  return perturbed;
}

Result<ExperimentResult> run_experiment(const config::ScenarioConfig& scenario,
                                        const ExperimentOptions& options) {
  const vehicle::VehicleOptions vehicle = config::vehicle_options(options.vehicle);

  // The run's clock starts when the formation reference does, start_delay_s after the first
  // formation (as react_manager does it).
  const TimeNs start = from_seconds(options.start_delay_s);

  // The world: the map with the static obstacles burned in, the scripted obstacles.
  Result<OccupancyGrid> world = sim::world_grid(scenario);
  if (!world.ok()) return world.error();
  const OccupancyGrid grid = std::move(world).value();
  Result<sim::ScriptedObstacles> scripted =
      sim::ScriptedObstacles::create(scenario.dynamic_obstacles, start);
  if (!scripted.ok()) return Error{scripted.error().message};
  Result<sim::Lidar2D> lidar_created = sim::Lidar2D::create();
  if (!lidar_created.ok()) return Error{lidar_created.error().message};
  sim::Lidar2D lidar = std::move(lidar_created).value();
  const sim::GridFreeSpace free_space(grid, lidar.options().occupied_threshold);

  // The manager.
  const manager::ManagerSetup setup = manager::setup_from_scenario(scenario);
  Result<formation::RouteReference> route =
      formation::RouteReference::create(setup.route, setup.speed, start);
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
    Result<agent::FormationPlanner> created =
        agent::FormationPlanner::create(planner, vehicle.wheelbase);
    if (!created.ok()) return created.error();
    robot.planner = std::make_unique<agent::FormationPlanner>(std::move(created).value());
    Result<agent::Controller> controller = agent::Controller::create(vehicle);
    if (!controller.ok()) return Error{controller.error().message};
    robot.controller = std::make_unique<agent::Controller>(std::move(controller).value());
    Result<planning::PlanPublication> publication =
        planning::PlanPublication::create(config::plan_publication_options(options.planner));
    if (!publication.ok()) return publication.error();
    robot.publication.emplace(std::move(publication).value());
    robots.push_back(std::move(robot));
  }

  Result<vehicle::BicycleModel> bicycle = vehicle::BicycleModel::create(vehicle);
  if (!bicycle.ok()) return Error{bicycle.error().message};

  sim::MetricsOptions metrics_options;
  metrics_options.vehicle = vehicle;
  sim::GroundTruthMetrics metrics(metrics_options, &grid, scenario.static_obstacles);

  std::optional<sim::RunRecorder> recorder;
  if (options.record) {
    sim::RunRecorderOptions recorder_options;
    recorder_options.vehicle = vehicle;
    recorder.emplace(recorder_options, scenario, grid, start);
  }

  ExperimentResult result;
  std::vector<double> plan_ms;
  std::optional<formation::MovingFormation> formation;
  std::vector<RobotState> states(robots.size());
  std::vector<PlannedTrajectory> others;
  std::map<RobotId, Eigen::Vector2d> positions;
  std::map<RobotId, sim::RobotActivity> activity;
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

  TimeNs last_step = 0;
  for (TimeNs now = 0; now <= start + end; now += step) {
    last_step = now;
    for (std::size_t i = 0; i < robots.size(); ++i) {
      states[i].robot_id = robots[i].id;
      states[i].stamp = now;
      vehicle::assign_to(robots[i].state, states[i]);
    }
    const TrackedObstacles obstacles = scripted->at(now);

    for (const Robot& r : robots) positions[r.id] = r.state.pose.position;

    // Manager.
    if (now % manager_period == 0) {
      Result<manager::ManagerDecision> decision =
          formation_manager.update(now, positions, &grid, &obstacles);
      if (!decision.ok())
        return Error{"manager at t = " + std::to_string(to_seconds(now)) +
                     " s: " + decision.error().message};
      if (decision->publish) {
        if (formation) ++result.formation_changes;
        result.assignment_conflicts += formation::seed_path_conflicts(decision->formation).total();
        Result<formation::MovingFormation> moving =
            formation::MovingFormation::create(decision->formation);
        if (!moving.ok()) return moving.error();
        formation = std::move(moving).value();
        std::vector<RobotId> ids;
        for (const FormationSlot& slot : formation->formation().slots) ids.push_back(slot.robot_id);
        if (Result<bool> set = metrics.set_desired_formation(ids, formation->offsets());
            !set.ok()) {
          return Error{set.error().message};
        }
        for (Robot& r : robots) {
          if (Result<bool> taken = r.planner->set_formation(formation->formation()); !taken.ok()) {
            return taken.error();
          }
        }
        if (recorder) recorder->formation_changed(std::max(now, start));
      }
    }

    // LiDAR.
    if (now % scan_period == 0) {
      sim::ScanScene scene;
      scene.grid = &grid;
      scene.grid_free_space = &free_space;
      scene.discs = sim::discs_of(obstacles);
      for (const Robot& r : robots) {
        scene.robots.push_back({r.id, vehicle::footprint_at(r.state.pose, vehicle)});
      }
      for (Robot& r : robots) {
        r.scan_points = scan_points(lidar.scan(r.id, r.state.pose, now, scene));
        agent::mask_robot_returns(r.scan_points, states, r.id, vehicle, now);
      }
    }

    // Planners (each against the others' plans of the last cycle, as over DDS).
    if (now % plan_period == 0 && formation) {
      std::vector<PlannedTrajectory> chosen(robots.size());
      for (std::size_t i = 0; i < robots.size(); ++i) {
        Robot& r = robots[i];
        others.clear();
        for (std::size_t u = 0; u < robots.size(); ++u) {
          const auto& sent = robots[u].publication->last_sent();
          if (u != i && sent && !sent->pieces.empty()) others.push_back(*sent);
        }
        agent::PlanningInputs inputs;
        inputs.now = now;
        inputs.state = r.state;
        inputs.others = others;
        inputs.static_points = &r.scan_points;
        inputs.obstacles = &obstacles;
        const auto solve_start = std::chrono::steady_clock::now();
        Result<planning::PlannerOutput> out = r.planner->plan(inputs);
        plan_ms.push_back(std::chrono::duration<double, std::milli>(
                              std::chrono::steady_clock::now() - solve_start)
                              .count());
        if (!out.ok()) {
          return Error{"robot " + std::to_string(r.id) +
                       " at t = " + std::to_string(to_seconds(now)) + " s: " + out.error().message};
        }
        ++result.planning_cycles;
        if (out->plan.outcome != planning::PlanOutcome::kOptimized) {
          ++result.safety_fallbacks;
          if (spdlog::should_log(spdlog::level::debug)) {
            spdlog::debug("t {:.2f} s: robot {} at ({:.2f}, {:.2f}): safety fallback ({})",
                          to_seconds(now - start), r.id, r.state.pose.position.x(),
                          r.state.pose.position.y(), planning::describe_fallback(*out, now));
          }
        }
        chosen[i] = out->plan.trajectory;
      }
      // What goes on react/trajectory: the others see the last plan each robot sent.
      for (std::size_t i = 0; i < robots.size(); ++i) {
        Robot& r = robots[i];
        if (r.publication->offer(chosen[i], now)) ++result.plans_sent;
        r.trajectory = std::move(chosen[i]);
      }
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
        r.aeb = out.aeb.command.emergency_stop;
        r.command.speed = out.command.speed;
        r.command.steering = out.command.steering;
        r.command.emergency_stop = out.aeb.command.emergency_stop;
      }
    }

    const bool running = now >= start;
    if (running) metrics.add_step(now, states, obstacles);
    if (recorder && running) {
      for (const Robot& r : robots) activity[r.id] = {&r.trajectory, r.aeb, false};
      recorder->add_step(now, states, activity, formation ? &*formation : nullptr, obstacles,
                         metrics.summary().last_formation_error);
    }

    // Goal: the virtual centre at the goal and every robot within the tolerance of its slot.
    if (!goal_time && formation && running &&
        formation->at_goal(now, positions, scenario.goal.position, scenario.goal.tolerance)) {
      goal_time = now;
    }
    result.simulated_s = to_seconds(now - start);
    if (goal_time && now >= *goal_time + from_seconds(options.settle_s)) break;

    // Bodies.
    for (Robot& r : robots) {
      Result<vehicle::VehicleState> next = bicycle->step(r.state, r.command, options.sim_step_s);
      if (!next.ok()) return Error{"robot " + std::to_string(r.id) + ": " + next.error().message};
      r.state = *next;
    }
  }

  sim::take_ground_truth(metrics.summary(), start, result);
  result.goal_reached = goal_time.has_value();
  if (!result.goal_reached && formation) {
    result.robots_off_slot =
        sim::robots_off_slot(*formation, last_step, states, scenario.goal.tolerance);
  }
  result.time_to_goal_s = goal_time ? to_seconds(*goal_time - start) : result.simulated_s;
  result.plan_ms.median = percentile(plan_ms, 0.5);
  result.plan_ms.p99 = percentile(plan_ms, 0.99);
  if (recorder) result.record = recorder->take();
  return result;
}

}  // namespace react::experiment
