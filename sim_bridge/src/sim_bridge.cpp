#include "react/sim/sim_bridge.hpp"

#include <spdlog/spdlog.h>

#include <atomic>
#include <chrono>
#include <limits>
#include <map>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "react/can/config.hpp"
#include "react/canopen/fleet_options.hpp"
#include "react/canopen/node.hpp"
#include "react/canopen/virtual_drive.hpp"
#include "react/core/statistics.hpp"
#include "react/dds/publisher.hpp"
#include "react/dds/subscriber.hpp"
#include "react/formation/moving_formation.hpp"
#include "react/sim/lidar.hpp"
#include "react/sim/map.hpp"
#include "react/sim/metrics.hpp"
#include "react/sim/run_recorder.hpp"
#include "react/sim/scripted_obstacles.hpp"
#include "react/vehicle/bicycle_model.hpp"
#include "react/vehicle/footprint.hpp"

namespace react::sim {
namespace {

using Clock = std::chrono::steady_clock;

// Before the run starts the scripted obstacles wait at their first waypoint.
constexpr TimeNs kNotStarted = std::numeric_limits<TimeNs>::max() / 4;

// A robot's two drives as one bus participant, behind the robot's lock: the bus thread hands
// them frames while the physics step reads their motors.
class LockedDrives final : public canopen::CanNode {
 public:
  LockedDrives(std::mutex& mutex, can::CanBus& bus, canopen::VirtualCia402Drive& a,
               canopen::VirtualCia402Drive& b)
      : mutex_(mutex), bus_(bus), a_(a), b_(b) {}
  void on_frame(const can::CanFrame& frame, TimeNs now) override {
    std::lock_guard lock(mutex_);
    a_.on_frame(frame, now);
    b_.on_frame(frame, now);
  }
  void on_event(const can::BusEvent& event, TimeNs now) override {
    std::lock_guard lock(mutex_);
    a_.on_event(event, now);
    b_.on_event(event, now);
  }
  void update(TimeNs now) override {
    std::lock_guard lock(mutex_);
    update_locked(now);
  }
  // update() with the robot's lock held. What both drives send (heartbeats, TPDO1s) leaves as
  // one send_batch: one datagram per physics step on the UDP bus instead of up to four. A
  // failed send is lost, as a frame on a real bus would be; the bus counts it (send_errors).
  void update_locked(TimeNs now) {
    out_.clear();
    a_.update(now, out_);
    b_.update(now, out_);
    if (!out_.empty()) static_cast<void>(bus_.send_batch(out_.frames()));
  }

 private:
  std::mutex& mutex_;
  can::CanBus& bus_;
  canopen::VirtualCia402Drive& a_;
  canopen::VirtualCia402Drive& b_;
  can::FrameBatch out_;
};

canopen::VirtualDriveOptions drive_options(const canopen::Cia402DriverOptions& driver,
                                           canopen::DriveKind kind, double time_constant) {
  canopen::VirtualDriveOptions options;
  options.kind = kind;
  options.node =
      kind == canopen::DriveKind::kTraction ? driver.traction_node : driver.steering_node;
  options.time_constant = time_constant;
  return options;
}

std::unique_ptr<can::CanBus> open_bus_or_throw(const config::RobotConfig& robot) {
  auto bus = can::open_bus(can::bus_options(robot.can));
  if (!bus.ok()) {
    throw std::runtime_error("robot " + std::to_string(robot.id) + ": CAN bus " +
                             robot.can.interface + ": " + bus.error().message);
  }
  return std::move(bus).value();
}

// One simulated robot: its drives on its bus, and its body.
struct SimRobot {
  SimRobot(const config::RobotConfig& robot, const config::ScenarioRobot& start,
           const vehicle::VehicleOptions& vehicle)
      : id(robot.id),
        driver(canopen::driver_options(robot)),
        bus(open_bus_or_throw(robot)),
        traction(*bus,
                 drive_options(driver, canopen::DriveKind::kTraction, vehicle.speed_time_constant)),
        steering(*bus, drive_options(driver, canopen::DriveKind::kSteering,
                                     vehicle.steering_time_constant)),
        drives(mutex, *bus, traction, steering) {
    state.pose = start.pose;
  }

  RobotId id;
  canopen::Cia402DriverOptions driver;  // the scaling the agent's driver uses
  std::unique_ptr<can::CanBus> bus;
  std::mutex mutex;
  canopen::VirtualCia402Drive traction;
  canopen::VirtualCia402Drive steering;
  LockedDrives drives;
  std::thread thread;
  vehicle::VehicleState state;
  std::uint64_t state_seq = 0;
  std::uint64_t scan_seq = 0;
};

}  // namespace

// Counters the DDS listener threads update (every agent status and trajectory sample).
struct AgentObservations {
  std::mutex mutex;
  std::map<RobotId, bool> aeb_active;
  int aeb_triggers = 0;
  std::vector<double> plan_ms;
  int planning_cycles = 0;  // trajectory samples (the plans sent), all robots
  // Each agent's own counters (AgentStatus.planning_cycles, safety_fallbacks) as last reported,
  // and as they were when the run started: the run's share is the difference.
  struct PlannerCounters {
    std::uint64_t cycles = 0;
    std::uint64_t fallbacks = 0;
  };
  std::map<RobotId, PlannerCounters> latest;
  std::map<RobotId, PlannerCounters> at_start;
};

vehicle::VehicleOptions kinematic(vehicle::VehicleOptions v) {
  v.speed_time_constant = 0.0;
  v.steering_time_constant = 0.0;
  return v;
}

template <class T>
T value_or_throw(Result<T> result, const std::string& what) {
  if (!result.ok()) throw std::runtime_error(what + ": " + result.error().message);
  return std::move(result).value();
}

std::vector<RobotId> scenario_ids(const config::ScenarioConfig& scenario,
                                  const config::FleetConfig& fleet) {
  std::vector<RobotId> ids;
  for (const config::ScenarioRobot& r : scenario.robots) {
    const bool known = std::any_of(fleet.robots.begin(), fleet.robots.end(),
                                   [&](const config::RobotConfig& f) { return f.id == r.id; });
    if (!known) {
      throw std::runtime_error("scenario " + scenario.name + ": robot " + std::to_string(r.id) +
                               " is not in the fleet (" + fleet.source + ")");
    }
    ids.push_back(r.id);
  }
  return ids;
}

struct SimBridge::Impl {
  Impl(dds::Participant& participant, const config::ScenarioConfig& s,
       const config::FleetConfig& fleet, const vehicle::VehicleOptions& v,
       const SimBridgeOptions& o)
      : scenario(s),
        vehicle(v),
        options(o),
        ids(scenario_ids(s, fleet)),
        grid(value_or_throw(world_grid(s), "scenario " + s.name)),
        scripted(value_or_throw(ScriptedObstacles::create(s.dynamic_obstacles, kNotStarted),
                                "scenario " + s.name)),
        lidar(value_or_throw(Lidar2D::create(), "LiDAR")),
        lidar_free_space(grid, lidar.options().occupied_threshold),
        kinematics(value_or_throw(vehicle::BicycleModel::create(kinematic(v)), "vehicle")),
        metrics(metrics_options(v), &grid, s.static_obstacles),
        map_pub(participant),
        state_pub(participant, {dds::RobotRoster(ids), {}}),
        scan_pub(participant, {dds::RobotRoster(ids), {}}),
        obstacle_pub(participant),
        formation_sub(participant, dds::Subscriber<dds::FormationTopic>::Options::for_roster(
                                       dds::RobotRoster(ids))),
        trajectory_sub(participant, trajectory_options(dds::RobotRoster(ids), observed)),
        status_sub(participant, status_options(dds::RobotRoster(ids), observed)) {
    for (const config::ScenarioRobot& start : s.robots) {
      const auto robot =
          std::find_if(fleet.robots.begin(), fleet.robots.end(),
                       [&](const config::RobotConfig& f) { return f.id == start.id; });
      robots.push_back(std::make_unique<SimRobot>(*robot, start, v));
    }
    if (o.record) {
      RunRecorderOptions recorder_options;
      recorder_options.vehicle = v;
      recorder.emplace(recorder_options, s, grid);
    }
    states.resize(robots.size());
  }

  // Every trajectory sample is one planning cycle of its agent.
  static dds::Subscriber<dds::TrajectoryTopic>::Options trajectory_options(
      dds::RobotRoster roster, std::shared_ptr<AgentObservations> observed) {
    dds::Subscriber<dds::TrajectoryTopic>::Options o;
    o.roster = std::move(roster);
    o.on_sample = [observed](const PlannedTrajectory&) {
      std::lock_guard lock(observed->mutex);
      ++observed->planning_cycles;
    };
    return o;
  }
  // Every status sample: AEB engagements (rising edges) and the last plan's time.
  static dds::Subscriber<dds::AgentStatusTopic>::Options status_options(
      dds::RobotRoster roster, std::shared_ptr<AgentObservations> observed) {
    dds::Subscriber<dds::AgentStatusTopic>::Options o;
    o.roster = std::move(roster);
    o.on_sample = [observed](const AgentStatus& status) {
      std::lock_guard lock(observed->mutex);
      bool& active = observed->aeb_active[status.robot_id];
      if (status.aeb_active && !active) ++observed->aeb_triggers;
      active = status.aeb_active;
      if (status.mode == AgentMode::kFollowing && status.plan_time_ms > 0.0) {
        observed->plan_ms.push_back(status.plan_time_ms);
      }
      observed->latest[status.robot_id] = {status.planning_cycles, status.safety_fallbacks};
    };
    return o;
  }

  static MetricsOptions metrics_options(const vehicle::VehicleOptions& v) {
    MetricsOptions m;
    m.vehicle = v;
    return m;
  }

  void start_drives();
  void stop_drives();
  void move_bodies(TimeNs now, double dt);
  void publish_scans(TimeNs now, const TrackedObstacles& obstacles);
  void take_formation(TimeNs now);
  void observe(TimeNs now, const TrackedObstacles& obstacles);

  config::ScenarioConfig scenario;
  vehicle::VehicleOptions vehicle;
  SimBridgeOptions options;
  std::vector<RobotId> ids;
  OccupancyGrid grid;
  ScriptedObstacles scripted;
  Lidar2D lidar;
  GridFreeSpace lidar_free_space;    // of grid, for the LiDAR's threshold
  vehicle::BicycleModel kinematics;  // the drives carry the lag: the body is kinematic
  GroundTruthMetrics metrics;
  std::optional<RunRecorder> recorder;

  std::shared_ptr<AgentObservations> observed = std::make_shared<AgentObservations>();
  render::RunRecord no_record;  // record() without options.record
  dds::Publisher<dds::MapTopic> map_pub;
  dds::Publisher<dds::RobotStateTopic> state_pub;
  dds::Publisher<dds::ScanTopic> scan_pub;
  dds::Publisher<dds::ObstaclesTopic> obstacle_pub;
  dds::Subscriber<dds::FormationTopic> formation_sub;
  dds::Subscriber<dds::TrajectoryTopic> trajectory_sub;
  dds::Subscriber<dds::AgentStatusTopic> status_sub;

  std::vector<std::unique_ptr<SimRobot>> robots;
  std::vector<RobotState> states;
  std::atomic<bool> drives_running{false};

  RunPhase phase = RunPhase::kWaiting;
  bool map_published = false;
  std::optional<formation::MovingFormation> formation;
  TimeNs run_start = kNotStarted;
  std::optional<TimeNs> goal_time;
  std::optional<TimeNs> last_step;
  std::optional<TimeNs> first_step;
  TimeNs next_scan = 0;
  TimeNs next_obstacles = 0;
  std::uint64_t obstacle_seq = 0;
  std::uint64_t formations_seen = 0;  // formation_sub's accepted count at the last look
  RunSummary summary;
};

void SimBridge::Impl::start_drives() {
  drives_running = true;
  const TimeNs now = canopen::steady_now();
  for (auto& robot : robots) {
    {
      std::lock_guard lock(robot->mutex);
      robot->traction.power_on(now);
      robot->steering.power_on(now);
    }
    SimRobot* r = robot.get();
    // Frames as they come. The drives' own timers (heartbeat, TPDO event timer) run in the
    // physics step, which updates them at physics_rate_hz: this thread only waits for frames
    // (stop_drives() wakes it).
    r->thread = std::thread([this, r] {
      while (drives_running.load()) {
        canopen::pump(*r->bus, r->drives, std::chrono::milliseconds(200), canopen::steady_now);
      }
    });
  }
}

void SimBridge::Impl::stop_drives() {
  drives_running = false;
  for (auto& robot : robots) robot->bus->wake();
  for (auto& robot : robots) {
    if (robot->thread.joinable()) robot->thread.join();
  }
}

void SimBridge::Impl::move_bodies(TimeNs now, double dt) {
  for (std::size_t i = 0; i < robots.size(); ++i) {
    SimRobot& r = *robots[i];
    double speed = 0.0;
    double steering = 0.0;
    {
      std::lock_guard lock(r.mutex);
      r.drives.update_locked(canopen::steady_now());
      speed = canopen::traction_metres(r.driver.traction, r.traction.velocity());
      steering = canopen::steering_radians(r.driver.steering, r.steering.position());
    }
    // The body follows the drives: from the last measured speed and angle to these, over dt.
    if (dt > 0.0) {
      vehicle::VehicleCommand command;
      command.speed = speed;
      command.steering = steering;
      Result<vehicle::VehicleState> next = kinematics.step(r.state, command, dt);
      if (next.ok()) {
        next.value().acceleration = (next->speed - r.state.speed) / dt;
        r.state = *next;
      } else {
        spdlog::error("robot {}: {}", r.id, next.error().message);
      }
    }
    RobotState& out = states[i];
    out.robot_id = r.id;
    out.seq = ++r.state_seq;
    out.stamp = now;
    vehicle::assign_to(r.state, out);
  }
}

void SimBridge::Impl::publish_scans(TimeNs now, const TrackedObstacles& obstacles) {
  ScanScene scene;
  scene.grid = &grid;
  scene.grid_free_space = &lidar_free_space;
  scene.discs = discs_of(obstacles);
  for (const auto& r : robots) {
    scene.robots.push_back({r->id, vehicle::footprint_at(r->state.pose, vehicle)});
  }
  for (const auto& r : robots) {
    LaserScan scan = lidar.scan(r->id, r->state.pose, now, scene);
    scan.seq = ++r->scan_seq;
    if (const auto refused = scan_pub.publish(scan)) {
      spdlog::error("scan of robot {} refused: {}", r->id, refused->detail);
    }
  }
}

void SimBridge::Impl::take_formation(TimeNs now) {
  // Only when a new formation arrived (no copy of the formation every step).
  const std::uint64_t accepted = formation_sub.statistics().accepted;
  if (accepted == formations_seen) return;
  formations_seen = accepted;
  const std::optional<Formation> latest = formation_sub.latest();
  if (!latest || (formation && latest->id <= formation->id())) return;
  Result<formation::MovingFormation> moving = formation::MovingFormation::create(*latest);
  if (!moving.ok()) {
    spdlog::error("formation {} ignored: {}", latest->id, moving.error().message);
    return;
  }
  if (!formation) {
    run_start = moving->route().start_time();
    scripted = value_or_throw(ScriptedObstacles::create(scenario.dynamic_obstacles, run_start),
                              "scenario " + scenario.name);
    if (recorder) recorder->set_start(run_start);
    spdlog::info("formation {}: the run starts in {:.2f} s", latest->id,
                 to_seconds(run_start - now));
  } else {
    ++summary.formation_changes;
    if (latest->columns != formation->formation().columns) ++summary.column_changes;
    spdlog::info("formation {}: {} columns", latest->id, latest->columns);
  }
  const int conflicts =
      formation::seed_path_conflicts(*latest, options.seed_conflict_tolerance).total();
  if (conflicts > 0) spdlog::warn("formation {}: {} seed path conflicts", latest->id, conflicts);
  summary.assignment_conflicts += conflicts;
  std::vector<RobotId> slot_ids;
  for (const FormationSlot& slot : latest->slots) slot_ids.push_back(slot.robot_id);
  if (Result<bool> set = metrics.set_desired_formation(slot_ids, moving->offsets()); !set.ok()) {
    spdlog::error("formation {}: {}", latest->id, set.error().message);
  }
  if (recorder) recorder->formation_changed(std::max(now, run_start));
  formation = std::move(moving).value();
}

void SimBridge::Impl::observe(TimeNs now, const TrackedObstacles& obstacles) {
  const std::size_t events_before = metrics.summary().collision_events.size();
  metrics.add_step(now, states, obstacles);
  const auto& events = metrics.summary().collision_events;
  for (std::size_t k = events_before; k < events.size(); ++k) {
    const CollisionReport c = report(events[k], run_start);
    spdlog::warn("collision at {:.2f} s: {} at ({:.2f}, {:.2f})", c.t_s, c.what, c.x, c.y);
  }
  std::map<RobotId, Eigen::Vector2d> positions;
  for (const RobotState& s : states) positions[s.robot_id] = s.pose.position;
  if (!goal_time && formation &&
      formation->at_goal(now, positions, scenario.goal.position, scenario.goal.tolerance)) {
    goal_time = now;
    spdlog::info("goal reached after {:.2f} s", to_seconds(now - run_start));
  }
  if (recorder) {
    std::map<RobotId, RobotActivity> activity;
    std::vector<PlannedTrajectory> plans;
    if (recorder->snapshot_due(now)) {
      plans = trajectory_sub.latest_per_key();
      for (const PlannedTrajectory& plan : plans) activity[plan.robot_id].plan = &plan;
      for (const AgentStatus& status : status_sub.latest_per_key()) {
        activity[status.robot_id].aeb = status.aeb_active;
        activity[status.robot_id].fault = status.mode == AgentMode::kFault;
      }
    }
    recorder->add_step(now, states, activity, formation ? &*formation : nullptr, obstacles,
                       metrics.summary().last_formation_error);
  }
}

SimBridge::SimBridge(dds::Participant& participant, const config::ScenarioConfig& scenario,
                     const config::FleetConfig& fleet, const vehicle::VehicleOptions& vehicle,
                     const SimBridgeOptions& options) {
  if (!(options.physics_rate_hz > 0.0) || !(options.scan_rate_hz > 0.0) ||
      !(options.obstacle_rate_hz > 0.0) || !(options.settle_s >= 0.0) ||
      !(options.max_duration_s >= 0.0) || !(options.start_timeout_s > 0.0)) {
    throw std::invalid_argument(
        "sim_bridge: rates and the start timeout must be > 0, settle and max duration >= 0");
  }
  impl_ = std::make_unique<Impl>(participant, scenario, fleet, vehicle, options);
  impl_->start_drives();
}

SimBridge::~SimBridge() { impl_->stop_drives(); }

RunPhase SimBridge::step(TimeNs now) {
  Impl& m = *impl_;
  if (m.phase == RunPhase::kFinished) return m.phase;
  const double dt = m.last_step ? std::clamp(to_seconds(now - *m.last_step), 0.0, 0.1) : 0.0;
  m.last_step = now;
  if (!m.first_step) m.first_step = now;
  if (!m.map_published) {
    OccupancyGrid map = m.grid;
    map.map_id = 1;
    map.stamp = now;
    if (const auto refused = m.map_pub.publish(map)) {
      throw std::runtime_error("sim_bridge: the map was refused: " + refused->detail);
    }
    m.map_published = true;
  }

  m.move_bodies(now, dt);
  for (const RobotState& s : m.states) {
    if (const auto refused = m.state_pub.publish(s)) {
      spdlog::error("state of robot {} refused: {}", s.robot_id, refused->detail);
    }
  }
  TrackedObstacles obstacles = m.scripted.at(now);
  if (now >= m.next_obstacles) {
    m.next_obstacles = now + from_seconds(1.0 / m.options.obstacle_rate_hz);
    obstacles.seq = ++m.obstacle_seq;
    if (const auto refused = m.obstacle_pub.publish(obstacles)) {
      spdlog::error("obstacles refused: {}", refused->detail);
    }
  }
  if (now >= m.next_scan) {
    m.next_scan = now + from_seconds(1.0 / m.options.scan_rate_hz);
    m.publish_scans(now, obstacles);
  }
  m.take_formation(now);

  if (m.phase == RunPhase::kWaiting && m.formation && now >= m.run_start) {
    m.phase = RunPhase::kRunning;
    {
      std::lock_guard lock(m.observed->mutex);
      m.observed->at_start = m.observed->latest;
    }
    spdlog::info("run started: scenario {}", m.scenario.name);
  }
  if (m.phase == RunPhase::kWaiting &&
      now - *m.first_step >= from_seconds(m.options.start_timeout_s)) {
    spdlog::error(
        "no formation started the run within {:.0f} s: is react_manager running, and "
        "is every agent ready? (the manager logs what it waits for)",
        m.options.start_timeout_s);
    m.phase = RunPhase::kFinished;
    return m.phase;
  }
  if (m.phase != RunPhase::kRunning) return m.phase;
  m.observe(now, obstacles);

  const double limit = m.options.max_duration_s > 0.0
                           ? std::min(m.options.max_duration_s, m.scenario.duration_s)
                           : m.scenario.duration_s;
  const bool settled = m.goal_time && now >= *m.goal_time + from_seconds(m.options.settle_s);
  const bool out_of_time = now >= m.run_start + from_seconds(limit);
  m.summary.simulated_s = to_seconds(now - m.run_start);
  if (settled || out_of_time) {
    m.phase = RunPhase::kFinished;
    spdlog::info("run finished after {:.2f} s: {}", m.summary.simulated_s,
                 settled ? "goal reached" : "out of time");
    if (!settled && m.formation) {
      m.summary.robots_off_slot =
          robots_off_slot(*m.formation, now, m.states, m.scenario.goal.tolerance);
      for (const RobotOffSlot& o : m.summary.robots_off_slot) {
        spdlog::warn(
            "robot {} ended at ({:.2f}, {:.2f}), {:.2f} m from its slot at ({:.2f}, {:.2f})",
            o.robot, o.position.x(), o.position.y(), o.distance, o.slot.x(), o.slot.y());
      }
    }
  }
  return m.phase;
}

RunPhase SimBridge::phase() const { return impl_->phase; }

bool SimBridge::started() const { return impl_->run_start != kNotStarted && impl_->formation; }

RunSummary SimBridge::summary() const {
  const Impl& m = *impl_;
  RunSummary s = m.summary;
  take_ground_truth(m.metrics.summary(), m.run_start, s);
  s.goal_reached = m.goal_time.has_value();
  s.time_to_goal_s = m.goal_time ? to_seconds(*m.goal_time - m.run_start) : s.simulated_s;
  std::lock_guard lock(m.observed->mutex);
  s.aeb_triggers = m.observed->aeb_triggers;
  // The agents' own counts when every robot reported them (a status comes at status_rate_hz,
  // 5 Hz by default, so the run's last 0.2 s or so may be missing), else the trajectory samples
  // seen and no fallback count.
  s.fallbacks_observed = !m.scenario.robots.empty();
  std::uint64_t cycles = 0;
  std::uint64_t fallbacks = 0;
  for (const auto& robot : m.scenario.robots) {
    const auto latest = m.observed->latest.find(robot.id);
    if (latest == m.observed->latest.end()) {
      s.fallbacks_observed = false;
      break;
    }
    const auto start = m.observed->at_start.find(robot.id);
    const AgentObservations::PlannerCounters base =
        start == m.observed->at_start.end() ? AgentObservations::PlannerCounters{} : start->second;
    // A restarted agent counts from 0 again: its counts since then.
    const bool restarted = latest->second.cycles < base.cycles;
    cycles += latest->second.cycles - (restarted ? 0 : base.cycles);
    fallbacks += latest->second.fallbacks - (restarted ? 0 : base.fallbacks);
  }
  s.planning_cycles = m.observed->planning_cycles;
  s.plans_sent = m.observed->planning_cycles;
  if (s.fallbacks_observed) {
    s.planning_cycles = static_cast<int>(cycles);
    s.safety_fallbacks = static_cast<int>(fallbacks);
  }
  s.plan_ms.median = percentile(m.observed->plan_ms, 0.5);
  s.plan_ms.p99 = percentile(m.observed->plan_ms, 0.99);
  return s;
}

const render::RunRecord& SimBridge::record() const {
  return impl_->recorder ? impl_->recorder->record() : impl_->no_record;
}

const config::ScenarioConfig& SimBridge::scenario() const { return impl_->scenario; }

}  // namespace react::sim
