#pragma once

#include <cstdint>
#include <filesystem>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "react/config/planner.hpp"
#include "react/config/scenario.hpp"
#include "react/config/vehicle.hpp"
#include "react/core/ids.hpp"
#include "react/core/result.hpp"
#include "react/render/run_record.hpp"
#include "react/sim/run_summary.hpp"

// The in-process harness (DESIGN layering rule 4): one scenario run with the same libraries as
// the processes (manager core, each robot's planner and controller, the simulator's map, LiDAR,
// scripted obstacles and ground-truth metrics), in simulated time, no DDS, no CAN: the
// controller's command drives the bicycle model directly. Deterministic: the planner's solver
// time cap is lifted so that its iterations, not the machine's speed, end every solve (plan_ms
// still reports the wall time each solve took).
namespace react::experiment {

// What the robots sense, as real robots do: their own and the others' poses on react/robot_state
// with noise and delay, LiDAR ranges with noise and dropouts, obstacle tracks that lag. The
// planners and controllers act on what is sensed, the bodies and the metrics on the truth.
// Defaults: exact and immediate. Deterministic: every draw comes from one generator seeded with
// `seed`, in the harness's fixed order.
struct SensingOptions {
  double pose_sigma_m = 0.0;       // normal noise on each sensed position, x and y [m], >= 0
  double heading_sigma_rad = 0.0;  // on each sensed heading [rad], >= 0
  double state_delay_s = 0.0;      // age of the states a robot acts on [s], in [0, 1]
  double scan_noise_m = 0.0;       // LiDAR range noise (LidarOptions::noise_stddev) [m], >= 0
  double scan_dropout = 0.0;       // probability that a ray returns nothing, in [0, 1)
  double track_lag_s = 0.0;        // age of the obstacle tracks [s], in [0, 1]
  std::uint64_t seed = 0;          // of the noise; default 0
};

// An error naming the first bad field, else true.
Result<bool> validate(const SensingOptions& sensing);

// When a robot counts as stuck: for stuck_time_s it has been off its slot, farther than the goal
// tolerance plus the distance the slot moves in trail_time_s, and has not come progress_m
// closer to it (new columns or members start the count again, slots only assigned again do not).
// trail_time_s allows for the tracking lag of a robot following its moving slot: the planner aims
// at the slot a horizon ahead, and robots trail a slot moving at 0.35 m/s by up to 0.45 m; once the
// slot stands (at the goal), only the tolerance counts.
struct ProgressOptions {
  double stuck_time_s = 10.0;  // [s], > 0; default 10 (a robot may wait that long for a gap)
  double progress_m = 0.05;    // [m], > 0; default 0.05
  double trail_time_s = 2.0;   // [s], >= 0; default 2
};

struct ExperimentOptions {
  config::PlannerConfig planner;  // planner.yaml (defaults if not loaded)
  config::VehicleConfig vehicle;  // vehicle.yaml
  double sim_step_s = 0.01;       // bicycle model and metrics step [s]
  double control_rate_hz = 50.0;  // controller (tracking + AEB)
  double manager_rate_hz = 2.0;   // formation decisions
  // The first formation is published at t = 0 and its reference starts moving this much later
  // [s], as react_manager's --start-delay (default 2): the run's clock (metrics, time to goal,
  // scripted obstacles, duration) starts then.
  double start_delay_s = 2.0;
  double scan_rate_hz = 10.0;  // LiDAR
  // After the goal is reached the run goes on this long (to see the formation settle) [s].
  double settle_s = 1.0;
  // Stop at the scenario's duration_s, or earlier at this many seconds when > 0 (tests).
  double max_duration_s = 0.0;
  // Keep what the pictures need (ExperimentResult::record); default false.
  bool record = false;
  SensingOptions sensing;
  ProgressOptions progress;
};

// A robot that stood off its slot (ProgressOptions), when it was first found stuck, and what
// held it: its plans over the stuck_time_s before t_s.
struct StuckRobot {
  RobotId robot = 0;
  double t_s = 0.0;                                    // since the run's start [s]
  Eigen::Vector2d position = Eigen::Vector2d::Zero();  // where it stood [m]
  double distance = 0.0;                               // from its slot [m]
  int plans = 0;                                       // its planning cycles then
  int refused = 0;  // of them, cycles whose candidate was not taken (PlanCycle::refused)
  // The most frequent reason among them (planning::refusal_reason); "" if none.
  std::string held_by;
};

// One planning cycle of a robot: when [s since the run's start], and why its candidate was not
// taken (planning::refusal_reason; empty if it was).
struct PlanCycle {
  double t_s = 0.0;
  std::string_view why;
  bool refused() const { return !why.empty(); }
};

// Fills stuck.plans, stuck.refused and stuck.held_by from the robot's `cycles` in
// [stuck.t_s - window_s, stuck.t_s] (ties between reasons: the one first seen).
void describe_stall(StuckRobot& stuck, std::span<const PlanCycle> cycles, double window_s);

// "186 of 200 plans refused, mostly too close to another robot" (StuckRobot over its stall).
std::string stall_summary(const StuckRobot& stuck);

// The metrics (sim::RunSummary, JSON keys in sim::to_json) and, with
// ExperimentOptions::record, the run for render::render_run.
struct ExperimentResult : sim::RunSummary {
  std::vector<StuckRobot> stuck_robots;
  // Manager updates that refused their input (the formation stayed as it was, as in
  // react_manager; the first is in the debug log).
  int manager_refusals = 0;
  // min_obstacle_clearance split (body to obstacle [m], MetricsSummary): to the map and the
  // static obstacles, to the moving ones; +inf where there is none.
  double min_static_clearance = std::numeric_limits<double>::infinity();
  double min_moving_clearance = std::numeric_limits<double>::infinity();
  // The smallest distance of a robot's reference point (rear-axle centre, what the planner's
  // d_thr_obs bounds) to a moving obstacle's disc [m]; +inf without moving obstacles.
  double min_moving_obstacle_distance = std::numeric_limits<double>::infinity();
  std::optional<render::RunRecord> record;
};

// Monte Carlo over the start poses (the multi-process runs never start two robots exactly
// where the scenario puts them, and their timing differs from run to run): each robot's start
// pose moved by independent normal offsets, x and y with position_sigma_m, the heading with
// heading_sigma_rad, drawn in the scenario's robot order from a generator seeded with `seed`.
// Deterministic: the same seed and sigmas give the same poses. Sigmas of 0 change nothing.
struct StartPerturbation {
  std::uint64_t seed = 0;
  double position_sigma_m = 0.0;   // [m], finite and >= 0
  double heading_sigma_rad = 0.0;  // [rad], finite and >= 0
};

// `scenario` with its robots' start poses perturbed (a robot moved into an obstacle shows as
// a collision at the start). Errors: a sigma that is negative or not finite.
Result<config::ScenarioConfig> perturb_starts(const config::ScenarioConfig& scenario,
                                              const StartPerturbation& perturbation);

// Runs `scenario`. Errors: the map or an obstacle cannot be loaded, the manager cannot form the
// formation, a planner or controller rejects its options.
Result<ExperimentResult> run_experiment(const config::ScenarioConfig& scenario,
                                        const ExperimentOptions& options = {});

}  // namespace react::experiment
