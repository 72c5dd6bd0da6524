#pragma once

#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "react/formation/moving_formation.hpp"
#include "react/sim/metrics.hpp"

// A run's metrics as the issue names them, the same whether the run was in process
// (react_experiment) or multi-process over DDS (react_sim_bridge's ground truth), so the two can
// be compared key by key.
namespace react::sim {

struct PlanTimes {
  double median = 0.0;  // [ms]
  double p99 = 0.0;
};

// A collision as the run summary reports it.
struct CollisionReport {
  double t_s = 0.0;  // since the run's start [s]
  std::string what;  // describe(CollisionEvent): "robot 5 and dynamic obstacle 1"
  double x = 0.0;    // where [m], map frame
  double y = 0.0;
};

// A robot farther than the goal tolerance from its slot when a run ended without the goal.
struct RobotOffSlot {
  RobotId robot = 0;
  Eigen::Vector2d position = Eigen::Vector2d::Zero();  // where it was [m]
  Eigen::Vector2d slot = Eigen::Vector2d::Zero();      // where it should have been [m]
  double distance = 0.0;                               // between the two [m]
};

struct RunSummary {
  double max_formation_error = 0.0;  // f_e, normalised Laplacian
  double mean_formation_error = 0.0;
  double min_robot_distance = 0.0;      // [m], +inf with fewer than two robots
  double min_obstacle_clearance = 0.0;  // [m], +inf with no obstacle
  int collisions = 0;
  std::vector<CollisionReport> collision_events;  // the first few collisions (kMaxCollisionEvents)
  bool goal_reached = false;
  std::vector<RobotOffSlot> robots_off_slot;  // at the end, if the goal was not reached
  double time_to_goal_s = 0.0;   // since the run's start; the run's length if not reached
  int formation_changes = 0;     // formations published after the first
  int column_changes = 0;        // of them, those with another number of columns than the last
  int assignment_conflicts = 0;  // seed-path conflicts over every formation (seed_path_conflicts)
  int aeb_triggers = 0;          // AEB engagements, all robots
  PlanTimes plan_ms;
  // Beyond the keys:
  double simulated_s = 0.0;  // the run's length [s]
  int planning_cycles = 0;
  int safety_fallbacks = 0;
  // Whether safety_fallbacks was observed: the sim_bridge has it from the agents' statuses
  // (AgentStatus.safety_fallbacks, their counts since the run started as last reported), and
  // prints it as null / "not observed" when an agent never reported.
  bool fallbacks_observed = true;
  // Plans on react/trajectory (planner.yaml publication): the harness counts what the robots
  // sent, the sim_bridge the trajectory samples it received in the run.
  int plans_sent = 0;
};

// Copies the ground-truth part (formation error, distances, clearance, collisions; the
// collisions' times counted from `run_start`).
void take_ground_truth(const MetricsSummary& metrics, TimeNs run_start, RunSummary& summary);
// The report of one collision event of a run that started at `run_start`.
CollisionReport report(const CollisionEvent& event, TimeNs run_start);

// The robots of `formation` farther than `tolerance` from their slots at t: what keeps a run
// from its goal.
std::vector<RobotOffSlot> robots_off_slot(const formation::MovingFormation& formation, TimeNs t,
                                          std::span<const RobotState> robots, double tolerance);

// {"max_formation_error":..,...,"plan_ms":{"median":..,"p99":..},...}; infinities as null.
std::string to_json(const RunSummary& summary);
// The same as an aligned human-readable table, titled with the scenario's name.
std::string to_text(const RunSummary& summary, std::string_view scenario);

}  // namespace react::sim
