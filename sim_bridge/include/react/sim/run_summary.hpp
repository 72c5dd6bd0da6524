#pragma once

#include <string>
#include <string_view>

#include "react/sim/metrics.hpp"

// A run's metrics as the issue names them, the same whether the run was in process
// (react_experiment) or multi-process over DDS (react_sim_bridge's ground truth), so the two can
// be compared key by key.
namespace react::sim {

struct PlanTimes {
  double median = 0.0;  // [ms]
  double p99 = 0.0;
};

struct RunSummary {
  double max_formation_error = 0.0;  // f_e, normalised Laplacian
  double mean_formation_error = 0.0;
  double min_robot_distance = 0.0;      // [m], +inf with fewer than two robots
  double min_obstacle_clearance = 0.0;  // [m], +inf with no obstacle
  int collisions = 0;
  bool goal_reached = false;
  double time_to_goal_s = 0.0;   // since the run's start; the run's length if not reached
  int formation_changes = 0;     // formations published after the first
  int assignment_conflicts = 0;  // seed-path conflicts over every formation (seed_path_conflicts)
  int aeb_triggers = 0;          // AEB engagements, all robots
  PlanTimes plan_ms;
  // Beyond the keys:
  double simulated_s = 0.0;  // the run's length [s]
  int planning_cycles = 0;
  int safety_fallbacks = 0;
  // Whether safety_fallbacks was observed: the agents do not report it over DDS (their plans'
  // outcomes stay inside them), so the sim_bridge's runs print it as null / "not observed".
  bool fallbacks_observed = true;
};

// Copies the ground-truth part (formation error, distances, clearance, collisions).
void take_ground_truth(const MetricsSummary& metrics, RunSummary& summary);

// {"max_formation_error":..,...,"plan_ms":{"median":..,"p99":..},...}; infinities as null.
std::string to_json(const RunSummary& summary);
// The same as an aligned human-readable table, titled with the scenario's name.
std::string to_text(const RunSummary& summary, std::string_view scenario);

}  // namespace react::sim
