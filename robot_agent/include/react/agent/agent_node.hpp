#pragma once

#include <memory>

#include "react/can/bus.hpp"
#include "react/canopen/driver.hpp"
#include "react/core/agent_status.hpp"
#include "react/dds/participant.hpp"
#include "react/dds/validation.hpp"
#include "react/planning/plan_publication.hpp"
#include "react/planning/planner.hpp"
#include "react/vehicle/options.hpp"

// The react_agent process's object (DESIGN "robot_agent"): one robot's FormationPlanner and
// Controller wired to DDS and to its drives. Two threads:
//  - planner, `planner_rate_hz` (20 Hz): the latest formation, own state, the others'
//    trajectories, the own scan and the tracked obstacles -> JSTP (with the solver's time cap),
//    the safety check -> react/trajectory, and the chosen trajectory to the controller;
//  - control, `control_rate_hz` (50 Hz), which also owns the CAN bus: cyclic, waking for the
//    control step and the CiA 402 driver's RPDO cycle only (the frames that came meanwhile are
//    read then; one thread: the driver needs no lock); tracking + AEB +
//    DriveSupervisor -> the drives; react/agent_status at `status_rate_hz` and on every change
//    of mode or faults.
// Inputs come from the subscribers' latest-sample caches, so neither loop waits on the network.
// The own state older than `state_timeout_s` brakes the robot (fault bit STATE_STALE). A drive
// fault brakes it too (DriveSupervisor) and is reset after a while if it clears (see
// fault_reset_interval_s). While the control loop reports mode starting, fault or braking, the
// robot does not drive its plans: the planner thread then publishes a stop plan from the last state
// (FormationPlanner::stop) instead of optimising, so that the others plan round where it stops.
namespace react::agent {

struct AgentNodeOptions {
  RobotId robot_id = 0;
  dds::RobotRoster roster = dds::RobotRoster::any();  // the fleet's ids
  planning::RobotPlannerOptions planner;              // robot_planner_options(planner.yaml)
  vehicle::VehicleOptions vehicle;                    // vehicle_options(vehicle.yaml)
  can::BusOptions bus;                                // bus_options(fleet.yaml robot can:)
  canopen::Cia402DriverOptions driver;                // driver_options(fleet.yaml robot)
  double planner_rate_hz = 20.0;                      // > 0; default 20 (planner.yaml rate_hz)
  double control_rate_hz = 50.0;                      // > 0; default 50
  double status_rate_hz = 5.0;                        // > 0; default 5
  double state_timeout_s = 0.3;  // own state older than this: brake [s], > 0; default 0.3
  // The other robots' states (the AEB's and the LiDAR masking's, both predicted from their
  // stamps) at most one per robot per this period [s], >= 0, 0 = every one; default 0.1. A
  // content filter the pose source's writer applies (dds::RobotFilter): N agents reading N
  // robots' 100 Hz states would otherwise cost N^2 deliveries.
  double others_state_period_s = 0.1;
  // Recovery from a drive fault (a lost heartbeat after a stall, an EMCY): while the robot is in
  // mode fault and the bus is up, the driver's fault reset is tried every
  // fault_reset_interval_s [s], at most max_fault_resets times in a row (a fault that comes
  // back at once is persistent: the robot then stays in fault until restarted). The count
  // starts again after fault_free_s without a fault. fault_reset_interval_s = 0: never.
  double fault_reset_interval_s = 2.0;
  int max_fault_resets = 3;
  double fault_free_s = 10.0;
  // Which new plans go on react/trajectory (plan_publication_options(planner.yaml)).
  planning::PlanPublicationOptions publication;
};

// Counters since start, for the log at shutdown and for benchmarks.
struct AgentCounters {
  std::uint64_t planning_cycles = 0;
  std::uint64_t planning_wakeups = 0;  // planning loop cycles, idle ones too (the watchdog's)
  std::uint64_t planning_deadline_misses = 0;  // cycles that started a period or more late
  std::uint64_t safety_fallbacks = 0;          // plans that were not the optimised candidate
  std::uint64_t plans_sent = 0;                // new plans beyond the publication tolerance
  std::uint64_t stop_plans = 0;  // planner cycles in mode starting, fault or braking: a stop plan
  std::uint64_t control_cycles = 0;
  std::uint64_t control_overruns = 0;  // control steps a period or more late
  std::uint64_t aeb_engagements = 0;
  std::uint64_t formations = 0;          // formations taken
  std::uint64_t formations_refused = 0;  // formations without our slot or with a bad reference
  std::uint64_t fault_resets = 0;        // fault resets tried (fault_reset_interval_s)
};

class AgentNode {
 public:
  // Opens the bus and creates the DDS entities. Throws (dds::DdsError, std::runtime_error) with
  // a message naming what failed: a bad option, the bus, DDS.
  AgentNode(dds::Participant& participant, const AgentNodeOptions& options);
  ~AgentNode();  // stop()s
  AgentNode(const AgentNode&) = delete;
  AgentNode& operator=(const AgentNode&) = delete;

  // Starts the drives' bring-up and both loops.
  void start();
  // Brakes, brings the drives down, publishes mode STOPPED and joins the loops. Idempotent.
  void stop();

  AgentStatus status() const;  // the last one published
  AgentCounters counters() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace react::agent
