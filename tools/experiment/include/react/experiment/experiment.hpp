#pragma once

#include <cstdint>
#include <filesystem>
#include <string>

#include "react/config/planner.hpp"
#include "react/config/scenario.hpp"
#include "react/config/vehicle.hpp"
#include "react/core/result.hpp"

// The in-process harness (DESIGN layering rule 4): one scenario run with the same libraries as
// the processes (manager core, each robot's planner and controller, the simulator's map, LiDAR,
// scripted obstacles and ground-truth metrics), in simulated time, no DDS, no CAN: the
// controller's command drives the bicycle model directly. Deterministic: the planner's solver
// time cap is lifted so that its iterations, not the machine's speed, end every solve (plan_ms
// still reports the wall time each solve took).
namespace react::experiment {

struct ExperimentOptions {
  config::PlannerConfig planner;  // planner.yaml (defaults if not loaded)
  config::VehicleConfig vehicle;  // vehicle.yaml
  double sim_step_s = 0.01;       // bicycle model and metrics step [s]
  double control_rate_hz = 50.0;  // controller (tracking + AEB)
  double manager_rate_hz = 2.0;   // formation decisions
  double scan_rate_hz = 10.0;     // LiDAR
  // After the goal is reached the run goes on this long (to see the formation settle) [s].
  double settle_s = 1.0;
  // Stop at the scenario's duration_s, or earlier at this many seconds when > 0 (tests).
  double max_duration_s = 0.0;
};

struct PlanTimes {
  double median = 0.0;
  double p99 = 0.0;
};

// The metrics (JSON keys in to_json).
struct ExperimentResult {
  double max_formation_error = 0.0;
  double mean_formation_error = 0.0;
  double min_robot_distance = 0.0;
  double min_obstacle_clearance = 0.0;
  int collisions = 0;
  bool goal_reached = false;
  double time_to_goal_s = 0.0;  // simulated; the run's length if not reached
  int formation_changes = 0;    // formations published after the first
  int assignment_conflicts = 0;
  int aeb_triggers = 0;
  PlanTimes plan_ms;
  // Beyond the keys:
  double simulated_s = 0.0;
  int planning_cycles = 0;
  int safety_fallbacks = 0;
};

// Runs `scenario`. Errors: the map or an obstacle cannot be loaded, the manager cannot form the
// formation, a planner or controller rejects its options.
Result<ExperimentResult> run_experiment(const config::ScenarioConfig& scenario,
                                        const ExperimentOptions& options = {});

// {"max_formation_error":..,"mean_formation_error":..,...,"plan_ms":{"median":..,"p99":..}}.
std::string to_json(const ExperimentResult& result);

}  // namespace react::experiment
