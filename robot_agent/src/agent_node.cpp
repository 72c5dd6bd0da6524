#include "react/agent/agent_node.hpp"

#include <spdlog/spdlog.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "react/agent/controller.hpp"
#include "react/agent/formation_planner.hpp"
#include "react/agent/perception.hpp"
#include "react/canopen/node.hpp"
#include "react/core/scan.hpp"
#include "react/dds/publisher.hpp"
#include "react/dds/subscriber.hpp"
#include "react/log/logging.hpp"
#include "react/vehicle/bicycle_model.hpp"

namespace react::agent {
namespace {

using Clock = std::chrono::steady_clock;

Clock::duration period_of(double rate_hz) {
  return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / rate_hz));
}

// Advances `next` by one period; if the loop woke a period or more late, it skips the missed
// cycles (no burst of catch-up cycles) and returns true.
bool advance(Clock::time_point& next, Clock::duration period) {
  const Clock::time_point now = Clock::now();
  bool missed = false;
  if (now - next >= period) {
    next = now;
    missed = true;
  }
  next += period;
  return missed;
}

std::unique_ptr<can::CanBus> open_bus_or_throw(const can::BusOptions& options, RobotId id) {
  auto bus = can::open_bus(options);
  if (!bus.ok()) {
    throw std::runtime_error("robot " + std::to_string(id) + ": CAN bus " + options.interface +
                             ": " + bus.error().message);
  }
  return std::move(bus).value();
}

void check_options(const AgentNodeOptions& o) {
  if (o.robot_id == 0 || !o.roster.contains(o.robot_id)) {
    throw std::invalid_argument("agent: robot id " + std::to_string(o.robot_id) +
                                " is not in the fleet");
  }
  if (!(o.planner_rate_hz > 0.0) || !(o.control_rate_hz > 0.0) || !(o.status_rate_hz > 0.0) ||
      !(o.state_timeout_s > 0.0)) {
    throw std::invalid_argument("agent: rates and the state timeout must be > 0");
  }
  if (!(o.others_state_period_s >= 0.0) || !std::isfinite(o.others_state_period_s)) {
    throw std::invalid_argument("agent: others_state_period_s must be finite and >= 0");
  }
  if (!(o.fault_reset_interval_s >= 0.0) || o.max_fault_resets < 0 || !(o.fault_free_s >= 0.0)) {
    throw std::invalid_argument(
        "agent: fault_reset_interval_s, max_fault_resets and fault_free_s must be >= 0");
  }
  if (Result<bool> valid = canopen::validate(o.driver); !valid.ok()) {
    throw std::invalid_argument("agent: drives: " + valid.error().message);
  }
}

// Every other agent's plan. The planner evaluates each at global time (its absolute start time)
// and nothing here uses deadline or liveliness events, so no timers restarted on every sample of
// every robot.
dds::Subscriber<dds::TrajectoryTopic>::Options others_plans(const dds::RobotRoster& roster) {
  auto options = dds::Subscriber<dds::TrajectoryTopic>::Options::for_roster(roster);
  options.watch_writers = false;
  return options;
}

}  // namespace

struct AgentNode::Impl {
  Impl(dds::Participant& participant, const AgentNodeOptions& o)
      : options(o),
        formation_sub(participant,
                      dds::Subscriber<dds::FormationTopic>::Options::for_roster(o.roster)),
        // Its own state at the pose source's rate, the others' (for the AEB and the LiDAR
        // masking) at most every others_state_period_s, its own scan only.
        state_sub(participant,
                  dds::Subscriber<dds::RobotStateTopic>::Options::for_roster(
                      o.roster, dds::RobotFilter::with_others_every(
                                    o.robot_id, from_seconds(o.others_state_period_s)))),
        trajectory_sub(participant, others_plans(o.roster)),
        scan_sub(participant, dds::Subscriber<dds::ScanTopic>::Options::for_roster(
                                  o.roster, dds::RobotFilter::only(o.robot_id))),
        obstacle_sub(participant,
                     dds::Subscriber<dds::ObstaclesTopic>::Options::for_roster(o.roster)),
        trajectory_pub(participant, {o.roster, {}}),
        status_pub(participant, {o.roster, {}}),
        bus(open_bus_or_throw(o.bus, o.robot_id)),
        driver(*bus, o.driver),
        planner(make_planner(o)),
        controller(make_controller(o)),
        publication(make_publication(o)),
        plan_failure_log(5 * kNanosecondsPerSecond),
        formation_log(kNanosecondsPerSecond) {}

  static FormationPlanner make_planner(const AgentNodeOptions& o) {
    planning::RobotPlannerOptions planner = o.planner;
    planner.robot_id = o.robot_id;
    Result<FormationPlanner> created = FormationPlanner::create(planner, o.vehicle.wheelbase);
    if (!created.ok()) throw std::invalid_argument(created.error().message);
    return std::move(created).value();
  }
  static planning::PlanPublication make_publication(const AgentNodeOptions& o) {
    Result<planning::PlanPublication> created = planning::PlanPublication::create(o.publication);
    if (!created.ok()) throw std::invalid_argument("agent: " + created.error().message);
    return std::move(created).value();
  }
  static Controller make_controller(const AgentNodeOptions& o) {
    Result<Controller> created = Controller::create(o.vehicle);
    if (!created.ok()) throw std::invalid_argument("agent: " + created.error().message);
    return std::move(created).value();
  }

  void planner_loop();
  void plan_once(TimeNs now);
  // Stamps a new plan, sends it unless the publication keeps the last one; true if sent.
  bool offer(PlannedTrajectory& trajectory, TimeNs now);
  // The stop plan from `own` at `deceleration` (FormationPlanner::stop), offered and chosen.
  void publish_stop(const RobotState& own, double deceleration, TimeNs now);
  void take_formation();
  void control_loop();
  void control_once(TimeNs now, TimeNs steady_now);
  void recover(const SupervisedCommand& command, TimeNs steady_now);
  void publish_status(AgentStatus status);

  AgentNodeOptions options;
  dds::Subscriber<dds::FormationTopic> formation_sub;
  dds::Subscriber<dds::RobotStateTopic> state_sub;
  dds::Subscriber<dds::TrajectoryTopic> trajectory_sub;
  dds::Subscriber<dds::ScanTopic> scan_sub;
  dds::Subscriber<dds::ObstaclesTopic> obstacle_sub;
  dds::Publisher<dds::TrajectoryTopic> trajectory_pub;
  dds::Publisher<dds::AgentStatusTopic> status_pub;
  std::unique_ptr<can::CanBus> bus;
  canopen::Cia402Driver driver;  // control thread only
  FormationPlanner planner;      // planner thread only
  Controller controller;         // control thread only

  std::atomic<bool> running{false};
  std::thread planner_thread;
  std::thread control_thread;

  // Planner thread -> control thread and status.
  mutable std::mutex shared_mutex;
  std::shared_ptr<const PlannedTrajectory> chosen;
  std::uint32_t formation_id = 0;
  std::uint64_t trajectory_seq = 0;
  double plan_time_ms = 0.0;
  std::uint32_t iterations = 0;
  bool planner_failed = false;
  std::string planner_detail;
  // The control loop's last mode was starting, fault or braking (or it has not run yet): the robot
  // stands or is being stopped (drives not up, stopped or stopping, no fresh state) and does not
  // drive its plans.
  bool not_driving = true;
  // What the robot brakes with meanwhile [m/s^2] (braking_deceleration).
  double stop_deceleration = options.driver.max_acceleration;
  // The others without a fresh plan, as the planner sees them (stand_in_for_stale_plans): they
  // brake as this robot's drives do and stand for the check horizon.
  const StandInOptions stand_in{StandInOptions{}.stale_after_s, options.driver.max_acceleration,
                                options.planner.safety.check_horizon_s};
  AgentCounters counters;
  AgentStatus last_status;

  // Planner thread's reused buffers.
  std::vector<RobotState> plan_states;
  TrackedObstacles plan_obstacles;
  std::vector<Eigen::Vector2d> plan_points;
  std::vector<PlannedTrajectory> others;
  LaserScan plan_scan;
  std::uint64_t stamped_seq = 0;
  planning::PlanPublication publication;
  std::uint64_t formations_seen = 0;  // formation_sub's accepted count at the last look
  log::RateLimiter plan_failure_log;
  log::RateLimiter formation_log;
  log::RateLimiter fallback_log{kNanosecondsPerSecond / 4};

  // Control thread's.
  std::vector<RobotState> control_states;
  TrackedObstacles control_obstacles;
  std::vector<Eigen::Vector2d> control_points;
  LaserScan control_scan;
  std::uint64_t control_scan_seq = 0;
  bool ever_had_state = false;
  std::optional<TimeNs> fault_since;  // steady time the drives' fault began
  TimeNs last_fault = 0;              // steady time a drive fault was last seen
  TimeNs last_reset = 0;
  int resets_in_a_row = 0;
  TimeNs next_status = 0;
  std::uint64_t status_seq = 0;
};

void AgentNode::Impl::take_formation() {
  // Only when a new formation arrived (no copy of the formation every cycle).
  const std::uint64_t accepted = formation_sub.statistics().accepted;
  if (accepted == formations_seen) return;
  formations_seen = accepted;
  const std::optional<Formation> latest = formation_sub.latest();
  if (!latest) return;
  if (planner.formation() && latest->id <= planner.formation()->id()) return;
  const Result<bool> taken = planner.set_formation(*latest);
  std::lock_guard lock(shared_mutex);
  if (!taken.ok()) {
    ++counters.formations_refused;
    if (formation_log.allow(canopen::system_now())) {
      spdlog::error("formation {} refused: {}", latest->id, taken.error().message);
    }
    return;
  }
  if (*taken) {
    ++counters.formations;
    formation_id = latest->id;
    spdlog::info("formation {}: {} columns, slot {}", latest->id, latest->columns,
                 *planner.formation()->slot_index(options.robot_id));
  }
}

bool AgentNode::Impl::offer(PlannedTrajectory& trajectory, TimeNs now) {
  // A new plan is stamped when it was made (the solve has ended). It goes on the wire unless it
  // stays within the publication tolerance of the last one sent, which the others then keep; a
  // kept previous plan (its seq) is never sent again.
  if (trajectory.seq > stamped_seq) {
    trajectory.stamp = canopen::system_now();
    stamped_seq = trajectory.seq;
  }
  const bool send = publication.offer(trajectory, now);
  if (const auto refused = send ? trajectory_pub.publish(trajectory) : std::nullopt) {
    if (plan_failure_log.allow(now)) {
      spdlog::error("trajectory {} refused by the publisher: {}", trajectory.seq, refused->detail);
    }
  }
  return send;
}

void AgentNode::Impl::publish_stop(const RobotState& own, double deceleration, TimeNs now) {
  Result<PlannedTrajectory> stop =
      planner.stop(vehicle::from_robot_state(own), std::min(own.stamp, now), now, deceleration);
  if (!stop.ok()) {
    if (plan_failure_log.allow(now)) spdlog::error("no stop plan: {}", stop.error().message);
    return;
  }
  PlannedTrajectory trajectory = std::move(stop).value();
  const bool send = offer(trajectory, now);
  std::lock_guard lock(shared_mutex);
  ++counters.stop_plans;
  if (send) ++counters.plans_sent;
  trajectory_seq = trajectory.seq;
  chosen = std::make_shared<const PlannedTrajectory>(std::move(trajectory));
}

void AgentNode::Impl::plan_once(TimeNs now) {
  take_formation();
  if (!planner.formation()) return;  // idle until the manager speaks
  const RobotId self = options.robot_id;
  RobotState own;
  const bool have_state = state_sub.latest(self, own);
  bool stands = false;
  double deceleration = 0.0;
  {
    std::lock_guard lock(shared_mutex);
    stands = not_driving;
    deceleration = stop_deceleration;
  }
  // In modes starting, fault and braking the robot does not drive its plans (its drives are not
  // up, are stopped or stopping, its state is stale, or its AEB brakes): the others are told
  // where it stops, from its last state, instead of an optimised plan that drives on (an
  // AEB-held robot whose plan drove on into the robot ahead held that one by its safety check:
  // Monte Carlo field seed 816810478).
  if (stands) {
    if (have_state) publish_stop(own, deceleration, now);
    return;
  }
  if (!have_state || now - own.stamp > from_seconds(options.state_timeout_s)) {
    return;  // the control loop brakes and reports the stale state
  }
  state_sub.latest_per_key(plan_states);
  const std::vector<RobotState>& states = plan_states;
  trajectory_sub.latest_per_key(others);
  std::erase_if(others, [self](const PlannedTrajectory& t) { return t.robot_id == self; });
  stand_in_for_stale_plans(others, states, self, now, stand_in);
  plan_points.clear();
  if (scan_sub.latest(self, plan_scan)) {
    scan_points(plan_scan, plan_points);
    mask_robot_returns(plan_points, states, self, options.vehicle, plan_scan.stamp);
  }
  const bool have_obstacles = obstacle_sub.latest(0, plan_obstacles);

  PlanningInputs inputs;
  inputs.now = now;
  inputs.state = vehicle::from_robot_state(own);
  inputs.others = others;
  inputs.static_points = &plan_points;
  inputs.obstacles = have_obstacles ? &plan_obstacles : nullptr;
  const Clock::time_point start = Clock::now();
  Result<planning::PlannerOutput> out = planner.plan(inputs);
  const double ms = std::chrono::duration<double, std::milli>(Clock::now() - start).count();
  if (!out.ok()) {
    if (plan_failure_log.allow(now)) spdlog::error("planning failed: {}", out.error().message);
    std::lock_guard lock(shared_mutex);
    planner_failed = true;
    planner_detail = out.error().message;
    return;
  }
  PlannedTrajectory trajectory = std::move(out.value().plan.trajectory);
  const bool send = offer(trajectory, now);
  const planning::SafePlan& safe = out->plan;
  if (safe.outcome != planning::PlanOutcome::kOptimized && fallback_log.allow(now)) {
    spdlog::debug("safety fallback ({})", planning::describe_fallback(*out, now));
  }
  std::lock_guard lock(shared_mutex);
  ++counters.planning_cycles;
  if (send) ++counters.plans_sent;
  if (out->plan.outcome != planning::PlanOutcome::kOptimized) ++counters.safety_fallbacks;
  trajectory_seq = trajectory.seq;
  chosen = std::make_shared<const PlannedTrajectory>(std::move(trajectory));
  plan_time_ms = ms;
  iterations = static_cast<std::uint32_t>(out->solver.iterations);
  planner_failed = false;
  planner_detail.clear();
}

void AgentNode::Impl::planner_loop() {
  const Clock::duration period = period_of(options.planner_rate_hz);
  Clock::time_point next = Clock::now();
  while (running.load()) {
    std::this_thread::sleep_until(next);
    if (!running.load()) break;
    if (advance(next, period)) {
      std::lock_guard lock(shared_mutex);
      ++counters.planning_deadline_misses;
    }
    plan_once(canopen::system_now());
    std::lock_guard lock(shared_mutex);
    ++counters.planning_wakeups;
  }
}

void AgentNode::Impl::publish_status(AgentStatus status) {
  status.robot_id = options.robot_id;
  status.seq = ++status_seq;
  if (status.detail.size() > AgentStatus::kMaxDetailLength) {
    status.detail.resize(AgentStatus::kMaxDetailLength);
  }
  if (const auto refused = status_pub.publish(status)) {
    spdlog::error("agent status refused by the publisher: {}", refused->detail);
  }
  std::lock_guard lock(shared_mutex);
  last_status = std::move(status);
}

void AgentNode::Impl::control_once(TimeNs now, TimeNs steady_now) {
  const RobotId self = options.robot_id;
  RobotState own;
  const bool have_state = state_sub.latest(self, own);
  const bool fresh = have_state && now - own.stamp <= from_seconds(options.state_timeout_s);
  ever_had_state = ever_had_state || have_state;
  state_sub.latest_per_key(control_states);
  const std::vector<RobotState>& states = control_states;
  if (scan_sub.latest(self, control_scan) && control_scan.seq != control_scan_seq) {
    control_scan_seq = control_scan.seq;
    scan_points(control_scan, control_points);
    mask_robot_returns(control_points, states, self, options.vehicle, control_scan.stamp);
  }
  const bool have_obstacles = obstacle_sub.latest(0, control_obstacles);
  std::shared_ptr<const PlannedTrajectory> trajectory;
  AgentStatus status;
  bool planner_failed_now = false;
  std::string planner_why;
  {
    std::lock_guard lock(shared_mutex);
    trajectory = chosen;
    status.formation_id = formation_id;
    status.trajectory_seq = trajectory_seq;
    status.plan_time_ms = plan_time_ms;
    status.iterations = iterations;
    status.planning_cycles = counters.planning_cycles;
    status.safety_fallbacks = counters.safety_fallbacks;
    planner_failed_now = planner_failed;
    planner_why = planner_detail;
  }

  ControlInputs inputs;
  inputs.now = now;
  inputs.state = vehicle::from_robot_state(own);
  // Without a fresh state the controller is told to stop where it is.
  inputs.trajectory = fresh && trajectory ? trajectory.get() : nullptr;
  inputs.scan_points = control_points;
  if (have_obstacles) {
    inputs.obstacles = control_obstacles.obstacles;
    inputs.obstacles_stamp = control_obstacles.stamp;
  }
  inputs.robots = states;
  inputs.self_id = self;
  inputs.driver = &driver.status();
  const ControlOutput out = controller.step(inputs);
  driver.command(fresh ? out.command.speed : 0.0, out.command.steering, steady_now);
  recover(out.command, steady_now);

  status.stamp = now;
  status.mode = out.command.mode;
  status.faults = out.command.faults;
  status.aeb_active = out.command.aeb_active;
  status.detail = out.command.detail;
  if (!fresh) {
    if (ever_had_state) {
      status.mode = AgentMode::kFault;
      status.faults |= kFaultStateStale;
      status.detail = "no fresh react/robot_state for this robot";
    } else if (status.mode != AgentMode::kFault) {
      status.mode = AgentMode::kStarting;
      status.detail = "waiting for react/robot_state";
    }
  } else if (status.mode == AgentMode::kFollowing && status.formation_id == 0) {
    status.mode = AgentMode::kIdle;
    status.detail = "waiting for react/formation";
  }
  if (planner_failed_now) {
    status.faults |= kFaultPlannerFailed;
    if (status.detail.empty()) status.detail = planner_why;
  }
  {
    std::lock_guard lock(shared_mutex);
    ++counters.control_cycles;
    if (out.aeb.engaged) ++counters.aeb_engagements;
    not_driving = status.mode == AgentMode::kStarting || status.mode == AgentMode::kFault ||
                  status.mode == AgentMode::kBraking;
    stop_deceleration = braking_deceleration(driver.status(), options.driver);
  }
  const bool changed = status.mode != last_status.mode || status.faults != last_status.faults ||
                       status.aeb_active != last_status.aeb_active ||
                       status.formation_id != last_status.formation_id;
  if (changed || now >= next_status) {
    // What the AEB brakes for, named only in what is published (it allocates).
    if (status.mode == AgentMode::kBraking && out.aeb.braking) {
      status.detail = describe_aeb(out.aeb, inputs);
    }
    if (changed && status.mode != last_status.mode) {
      spdlog::info("mode {}{}{}", to_string(status.mode), status.detail.empty() ? "" : ": ",
                   status.detail);
    }
    next_status = now + from_seconds(1.0 / options.status_rate_hz);
    publish_status(std::move(status));
  }
}

void AgentNode::Impl::recover(const SupervisedCommand& command, TimeNs steady_now) {
  if (!(options.fault_reset_interval_s > 0.0)) return;
  const TimeNs interval = from_seconds(options.fault_reset_interval_s);
  if (command.faults == 0) {
    fault_since.reset();
    if (steady_now - last_fault >= from_seconds(options.fault_free_s)) resets_in_a_row = 0;
    return;
  }
  last_fault = steady_now;
  if (!fault_since) fault_since = steady_now;
  // A bus that is off or down cannot carry a reset; the driver reconnects by itself.
  if ((command.faults & kFaultCanBusOff) != 0) return;
  if (steady_now - *fault_since < interval || steady_now - last_reset < interval) return;
  if (resets_in_a_row >= options.max_fault_resets) return;
  ++resets_in_a_row;
  last_reset = steady_now;
  spdlog::warn("fault reset {} of {}: {}", resets_in_a_row, options.max_fault_resets,
               command.detail);
  driver.fault_reset(steady_now);
  std::lock_guard lock(shared_mutex);
  ++counters.fault_resets;
}

void AgentNode::Impl::control_loop() {
  const Clock::duration period = period_of(options.control_rate_hz);
  const TimeNs period_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(period).count();
  driver.start(canopen::steady_now());
  Clock::time_point next = Clock::now();
  while (running.load()) {
    // Cyclic, as a hardware interface is read and written around a controller: read the frames
    // and events that came since the last wake-up, run the control step when it is due, then
    // let the driver write what it has due (heartbeat, RPDOs; a cycle due now carries the new
    // command in one batch). It sleeps until the next control step or the driver's
    // next cycle, whichever is first, and never wakes for a frame: the drives' TPDO1s and
    // heartbeats wait at most one RPDO cycle (pdo_period) in the socket, and each datagram
    // does not cost a wake-up of its own.
    canopen::pump_frames(*bus, driver, std::chrono::nanoseconds::zero(), canopen::steady_now);
    if (Clock::now() >= next) {
      if (advance(next, period)) {
        std::lock_guard lock(shared_mutex);
        ++counters.control_overruns;
      }
      control_once(canopen::system_now(), canopen::steady_now());
    }
    const TimeNs steady = canopen::steady_now();
    driver.update(steady);
    const std::chrono::nanoseconds driver_wait(
        std::clamp<TimeNs>(driver.next_due(steady) - steady, 0, period_ns));
    std::this_thread::sleep_for(
        std::clamp<Clock::duration>(std::min<Clock::duration>(next - Clock::now(), driver_wait),
                                    Clock::duration::zero(), period));
  }
  // Orderly stop: wheel speed 0 for a moment (the drives ramp down), then the drives down.
  const Clock::time_point until = Clock::now() + std::chrono::milliseconds(200);
  while (Clock::now() < until) {
    driver.command(0.0, 0.0, canopen::steady_now());
    canopen::pump(*bus, driver, std::chrono::milliseconds(5), canopen::steady_now);
  }
  driver.stop(canopen::steady_now());
  canopen::pump(*bus, driver, std::chrono::milliseconds(5), canopen::steady_now);
}

AgentNode::AgentNode(dds::Participant& participant, const AgentNodeOptions& options) {
  check_options(options);
  impl_ = std::make_unique<Impl>(participant, options);
}

AgentNode::~AgentNode() { stop(); }

void AgentNode::start() {
  if (impl_->running.exchange(true)) return;
  impl_->control_thread = std::thread([this] { impl_->control_loop(); });
  impl_->planner_thread = std::thread([this] { impl_->planner_loop(); });
}

void AgentNode::stop() {
  if (!impl_ || !impl_->running.exchange(false)) return;
  if (impl_->planner_thread.joinable()) impl_->planner_thread.join();
  if (impl_->control_thread.joinable()) impl_->control_thread.join();
  AgentStatus stopped = status();
  stopped.stamp = canopen::system_now();
  stopped.mode = AgentMode::kStopped;
  stopped.aeb_active = false;
  stopped.detail = "shut down";
  impl_->publish_status(std::move(stopped));
}

AgentStatus AgentNode::status() const {
  std::lock_guard lock(impl_->shared_mutex);
  return impl_->last_status;
}

AgentCounters AgentNode::counters() const {
  std::lock_guard lock(impl_->shared_mutex);
  return impl_->counters;
}

}  // namespace react::agent
