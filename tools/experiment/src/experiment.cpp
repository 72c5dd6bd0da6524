#include "react/experiment/experiment.hpp"

#include <spdlog/spdlog.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <deque>
#include <map>
#include <memory>
#include <numbers>
#include <optional>
#include <random>
#include <span>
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
  bool aeb = false;               // the AEB is braking
  std::vector<PlanCycle> cycles;  // every planning cycle (describe_stall)
};

// The robots' sensed states (SensingOptions): each robot's true state kept for state_delay_s,
// then read with noise.
class SensedStates {
 public:
  SensedStates(const SensingOptions& options, double step_s, std::size_t robots)
      : options_(options),
        delay_steps_(static_cast<std::size_t>(std::lround(options.state_delay_s / step_s))),
        history_(robots),
        noise_(options.seed) {}

  // Adds this step's true states and returns what the robots sense now.
  const std::vector<vehicle::VehicleState>& sense(const std::vector<Robot>& robots) {
    sensed_.resize(robots.size());
    for (std::size_t i = 0; i < robots.size(); ++i) {
      std::deque<vehicle::VehicleState>& past = history_[i];
      past.push_back(robots[i].state);
      while (past.size() > delay_steps_ + 1) past.pop_front();
      vehicle::VehicleState& s = sensed_[i];
      s = past.front();
      s.pose.position.x() += options_.pose_sigma_m * normal_(noise_);
      s.pose.position.y() += options_.pose_sigma_m * normal_(noise_);
      s.pose.heading += options_.heading_sigma_rad * normal_(noise_);
    }
    return sensed_;
  }

  // Drops each ray's return with probability scan_dropout.
  void drop_returns(LaserScan& scan) {
    if (options_.scan_dropout <= 0.0) return;
    for (float& range : scan.ranges) {
      if (uniform_(noise_) < options_.scan_dropout) range = std::numeric_limits<float>::infinity();
    }
  }

 private:
  SensingOptions options_;
  std::size_t delay_steps_;
  std::vector<std::deque<vehicle::VehicleState>> history_;
  std::vector<vehicle::VehicleState> sensed_;
  std::mt19937_64 noise_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  std::uniform_real_distribution<double> uniform_{0.0, 1.0};
};

// The sensor's world pose for a robot at `pose` (the LiDAR's mount, LidarOptions::mount).
Pose2 sensor_pose_at(const Pose2& pose, const Pose2& mount) {
  Pose2 sensor;
  sensor.position = pose.position + Eigen::Rotation2Dd(pose.heading) * mount.position;
  sensor.heading = pose.heading + mount.heading;
  return sensor;
}

// Finds the robots that stand off their slots (ProgressOptions), each reported once.
class ProgressMonitor {
 public:
  ProgressMonitor(const ProgressOptions& options, double tolerance, TimeNs run_start)
      : options_(options), tolerance_(tolerance), run_start_(run_start) {}

  // A new formation (not one that only assigned the slots again): every robot's count starts
  // again.
  void restart() { progress_.clear(); }

  void add_step(TimeNs now, const formation::MovingFormation& formation,
                std::span<const RobotState> robots) {
    const double off_slot =
        tolerance_ + formation.slot_velocity(now).norm() * options_.trail_time_s;
    for (const RobotState& robot : robots) {
      const auto slot = formation.slot_index(robot.robot_id);
      if (!slot) continue;
      const double d = (robot.pose.position - formation.slot_position(*slot, now)).norm();
      Progress& p = progress_.try_emplace(robot.robot_id, Progress{d, now}).first->second;
      if (d <= off_slot || d < p.best - options_.progress_m) {
        p = Progress{d, now};
      } else if (now - p.since > from_seconds(options_.stuck_time_s) && !reported(robot.robot_id)) {
        StuckRobot& stuck = stuck_.emplace_back();
        stuck.robot = robot.robot_id;
        stuck.t_s = to_seconds(now - run_start_);
        stuck.position = robot.pose.position;
        stuck.distance = d;
      }
    }
  }

  const std::vector<StuckRobot>& stuck() const { return stuck_; }

 private:
  struct Progress {
    double best = 0.0;  // the nearest it came to its slot since `since` [m]
    TimeNs since = 0;   // when it last came progress_m closer
  };
  bool reported(RobotId id) const {
    return std::any_of(stuck_.begin(), stuck_.end(),
                       [id](const StuckRobot& s) { return s.robot == id; });
  }
  ProgressOptions options_;
  double tolerance_;
  TimeNs run_start_;
  std::map<RobotId, Progress> progress_;
  std::vector<StuckRobot> stuck_;
};

}  // namespace

Result<bool> validate(const SensingOptions& s) {
  const auto bad = [](const char* field, double value) {
    return Error{std::string("sensing: ") + field + " out of range: " + std::to_string(value)};
  };
  const auto at_least_0 = [](double v) { return std::isfinite(v) && v >= 0.0; };
  if (!at_least_0(s.pose_sigma_m)) return bad("pose_sigma_m", s.pose_sigma_m);
  if (!at_least_0(s.heading_sigma_rad)) return bad("heading_sigma_rad", s.heading_sigma_rad);
  if (!(at_least_0(s.state_delay_s) && s.state_delay_s <= 1.0))
    return bad("state_delay_s", s.state_delay_s);
  if (!at_least_0(s.scan_noise_m)) return bad("scan_noise_m", s.scan_noise_m);
  if (!(at_least_0(s.scan_dropout) && s.scan_dropout < 1.0))
    return bad("scan_dropout", s.scan_dropout);
  if (!(at_least_0(s.track_lag_s) && s.track_lag_s <= 1.0))
    return bad("track_lag_s", s.track_lag_s);
  return true;
}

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

void describe_stall(StuckRobot& stuck, std::span<const PlanCycle> cycles, double window_s) {
  stuck.plans = 0;
  stuck.refused = 0;
  std::vector<std::pair<std::string_view, int>> reasons;  // in the order first seen
  for (const PlanCycle& cycle : cycles) {
    if (cycle.t_s < stuck.t_s - window_s || cycle.t_s > stuck.t_s) continue;
    ++stuck.plans;
    if (!cycle.refused()) continue;
    ++stuck.refused;
    const auto seen = std::find_if(reasons.begin(), reasons.end(),
                                   [&](const auto& reason) { return reason.first == cycle.why; });
    if (seen == reasons.end()) {
      reasons.emplace_back(cycle.why, 1);
    } else {
      ++seen->second;
    }
  }
  const auto most =
      std::max_element(reasons.begin(), reasons.end(),
                       [](const auto& a, const auto& b) { return a.second < b.second; });
  stuck.held_by = most == reasons.end() ? "" : std::string(most->first);
}

std::string stall_summary(const StuckRobot& stuck) {
  std::string text =
      std::to_string(stuck.refused) + " of " + std::to_string(stuck.plans) + " plans refused";
  if (!stuck.held_by.empty()) text += ", mostly " + stuck.held_by;
  return text;
}

Result<ExperimentResult> run_experiment(const config::ScenarioConfig& scenario,
                                        const ExperimentOptions& options) {
  const vehicle::VehicleOptions vehicle = config::vehicle_options(options.vehicle);
  if (Result<bool> sensing = validate(options.sensing); !sensing.ok()) return sensing.error();
  if (!(options.progress.stuck_time_s > 0.0 && options.progress.progress_m > 0.0 &&
        options.progress.trail_time_s >= 0.0)) {
    return Error{"progress: stuck_time_s and progress_m must be > 0, trail_time_s >= 0"};
  }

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
  sim::LidarOptions lidar_options;
  lidar_options.noise_stddev = options.sensing.scan_noise_m;
  lidar_options.seed = options.sensing.seed;
  Result<sim::Lidar2D> lidar_created = sim::Lidar2D::create(lidar_options);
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
  SensedStates sensing(options.sensing, options.sim_step_s, robots.size());
  std::vector<RobotState> sensed_states(robots.size());
  ProgressMonitor progress(options.progress, scenario.goal.tolerance, start);
  const TimeNs track_lag = from_seconds(options.sensing.track_lag_s);

  TimeNs last_step = 0;
  for (TimeNs now = 0; now <= start + end; now += step) {
    last_step = now;
    for (std::size_t i = 0; i < robots.size(); ++i) {
      states[i].robot_id = robots[i].id;
      states[i].stamp = now;
      vehicle::assign_to(robots[i].state, states[i]);
    }
    const TrackedObstacles obstacles = scripted->at(now);
    // What the robots act on (SensingOptions).
    const std::vector<vehicle::VehicleState>& sensed = sensing.sense(robots);
    for (std::size_t i = 0; i < robots.size(); ++i) {
      sensed_states[i].robot_id = robots[i].id;
      sensed_states[i].stamp = now;
      vehicle::assign_to(sensed[i], sensed_states[i]);
    }
    const TrackedObstacles tracks = scripted->at(std::max<TimeNs>(0, now - track_lag));

    for (const Robot& r : robots) positions[r.id] = r.state.pose.position;

    // Manager.
    if (now % manager_period == 0) {
      Result<manager::ManagerDecision> decision =
          formation_manager.update(now, positions, &grid, &obstacles);
      // A refused update leaves the formation as it is, as in react_manager (a moving obstacle
      // that narrows the width below one column for a moment); before the first, nothing runs.
      if (!decision.ok() && !formation) {
        return Error{"manager at t = " + std::to_string(to_seconds(now)) +
                     " s: " + decision.error().message};
      }
      if (!decision.ok()) {
        if (result.manager_refusals++ == 0) {
          spdlog::debug("t {:.2f} s: manager: {} (the formation stays)", to_seconds(now - start),
                        decision.error().message);
        }
      } else if (decision->publish) {
        if (formation) {
          ++result.formation_changes;
          if (decision->formation.columns != formation->formation().columns) {
            ++result.column_changes;
          }
        }
        result.assignment_conflicts += formation::seed_path_conflicts(decision->formation).total();
        Result<formation::MovingFormation> moving =
            formation::MovingFormation::create(decision->formation);
        if (!moving.ok()) return moving.error();
        formation = std::move(moving).value();
        // Slots assigned again to robots held off them, or moved across the route: their
        // counts go on (a robot the new slot does not bring progress_m closer still counts as
        // stuck).
        if (!decision->reassigned && !decision->shifted) progress.restart();
        if (spdlog::should_log(spdlog::level::debug)) {
          std::string slots;
          for (const FormationSlot& slot : decision->formation.slots) {
            const Eigen::Vector2d p = positions.at(slot.robot_id);
            slots += fmt::format(" robot {} at ({:.2f}, {:.2f}) to ({:.2f}, {:.2f});",
                                 slot.robot_id, p.x(), p.y(), slot.offset.x(), slot.offset.y());
          }
          spdlog::debug("t {:.2f} s: formation {} ({} columns), slot offsets:{}",
                        to_seconds(now - start), decision->formation.id,
                        decision->formation.columns, slots);
        }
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
      for (std::size_t i = 0; i < robots.size(); ++i) {
        Robot& r = robots[i];
        LaserScan scan = lidar.scan(r.id, r.state.pose, now, scene);
        scan.sensor_pose = sensor_pose_at(sensed[i].pose, lidar.options().mount);
        sensing.drop_returns(scan);
        r.scan_points = scan_points(scan);
        agent::mask_robot_returns(r.scan_points, sensed_states, r.id, vehicle, now);
      }
    }

    // Planners (each against the others' plans of the last cycle, as over DDS).
    if (now % plan_period == 0 && formation) {
      std::vector<PlannedTrajectory> chosen(robots.size());
      for (std::size_t i = 0; i < robots.size(); ++i) {
        Robot& r = robots[i];
        // While its AEB brakes the robot does not drive its plans: the others are told where it
        // stops, as the agent does (AgentNode).
        if (r.aeb) {
          Result<PlannedTrajectory> stop =
              r.planner->stop(sensed[i], now, now, vehicle.max_acceleration);
          if (!stop.ok())
            return Error{"robot " + std::to_string(r.id) + ": " + stop.error().message};
          chosen[i] = std::move(stop).value();
          continue;
        }
        others.clear();
        for (std::size_t u = 0; u < robots.size(); ++u) {
          const auto& sent = robots[u].publication->last_sent();
          if (u != i && sent && !sent->pieces.empty()) others.push_back(*sent);
        }
        agent::PlanningInputs inputs;
        inputs.now = now;
        inputs.state = sensed[i];
        inputs.others = others;
        inputs.static_points = &r.scan_points;
        inputs.obstacles = &tracks;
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
        r.cycles.push_back({to_seconds(now - start), planning::refusal_reason(*out)});
        const PlanCycle& cycle = r.cycles.back();
        if (spdlog::should_log(spdlog::level::trace)) {
          const PlannedTrajectory& plan = out->plan.trajectory;
          const Eigen::Vector2d plan_end = plan.position_at(plan.end_time());
          const PlannedTrajectory& candidate = out->candidate;
          const Eigen::Vector2d ahead = candidate.pieces.empty()
                                            ? r.state.pose.position
                                            : candidate.position_at(now + from_seconds(0.5));
          spdlog::trace(
              "t {:.2f} s: robot {} at ({:.2f}, {:.2f}) heading {:.0f} deg, {:.2f} m/s: goal "
              "({:.2f}, {:.2f}), plan to ({:.2f}, {:.2f}) in {:.2f} s; the candidate from {} at "
              "({:.2f}, {:.2f}) at +0.5 s",
              to_seconds(now - start), r.id, r.state.pose.position.x(), r.state.pose.position.y(),
              r.state.pose.heading * 180.0 / std::numbers::pi, r.state.speed, out->goal.x(),
              out->goal.y(), plan_end.x(), plan_end.y(), plan.total_duration(),
              planning::to_string(out->initial_guess), ahead.x(), ahead.y());
        }
        if (cycle.refused()) {
          ++result.safety_fallbacks;
          if (spdlog::should_log(spdlog::level::debug)) {
            spdlog::debug(
                "t {:.2f} s: robot {} at ({:.2f}, {:.2f}) heading {:.0f} deg, {:.2f} m/s: safety "
                "fallback ({})",
                to_seconds(now - start), r.id, r.state.pose.position.x(), r.state.pose.position.y(),
                r.state.pose.heading * 180.0 / std::numbers::pi, r.state.speed,
                planning::describe_fallback(*out, now));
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
        inputs.state = sensed[i];
        inputs.trajectory = r.trajectory.pieces.empty() ? nullptr : &r.trajectory;
        inputs.scan_points = r.scan_points;
        inputs.obstacles = tracks.obstacles;
        inputs.obstacles_stamp = tracks.stamp;
        inputs.robots = sensed_states;
        inputs.self_id = r.id;
        const agent::ControlOutput out = r.controller->step(inputs);
        if (out.aeb.engaged) {
          ++result.aeb_triggers;
          if (spdlog::should_log(spdlog::level::debug)) {
            spdlog::debug(
                "t {:.2f} s: robot {} at ({:.2f}, {:.2f}), {:.2f} m/s, tracking asked {:.2f} m/s "
                "steering {:.2f} rad: AEB: {}",
                to_seconds(now - start), r.id, r.state.pose.position.x(), r.state.pose.position.y(),
                r.state.speed, out.tracking.command.speed, out.tracking.command.steering,
                agent::describe_aeb(out.aeb, inputs));
          }
        }
        r.aeb = out.aeb.braking;
        r.command.speed = out.command.speed;
        r.command.steering = out.command.steering;
        r.command.emergency_stop = out.aeb.command.emergency_stop;
      }
    }

    const bool running = now >= start;
    if (running) {
      metrics.add_step(now, states, obstacles);
      if (formation) progress.add_step(now, *formation, states);
    }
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
  result.min_static_clearance = metrics.summary().min_static_clearance;
  result.min_moving_clearance = metrics.summary().min_moving_clearance;
  result.min_moving_obstacle_distance = metrics.summary().min_moving_obstacle_distance;
  result.stuck_robots = progress.stuck();
  for (StuckRobot& stuck : result.stuck_robots) {
    const auto robot = std::find_if(robots.begin(), robots.end(),
                                    [&](const Robot& r) { return r.id == stuck.robot; });
    if (robot != robots.end()) describe_stall(stuck, robot->cycles, options.progress.stuck_time_s);
  }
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
