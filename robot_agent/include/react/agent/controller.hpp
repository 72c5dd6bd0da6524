#pragma once

#include <Eigen/Core>
#include <span>
#include <string>
#include <utility>

#include "react/agent/drive_supervisor.hpp"
#include "react/canopen/driver.hpp"
#include "react/core/obstacles.hpp"
#include "react/core/robot_state.hpp"
#include "react/core/trajectory.hpp"
#include "react/vehicle/aeb.hpp"
#include "react/vehicle/tracking_controller.hpp"

// The agent's 50 Hz control step (DESIGN: "controller loop at 50 Hz (tracking + AEB) driving the
// CiA 402 driver"): the tracking controller follows the planner's chosen trajectory, the AEB
// overrides it on its own perception (paper Sec. IV-D (6)), and the DriveSupervisor turns the
// result and the driver's state into the command the driver gets and the agent's mode.
//
// Pure: the caller passes time, state and perception in; no allocation per step.
namespace react::agent {

struct ControlInputs {
  TimeNs now = 0;
  vehicle::VehicleState state;  // measured (pose of the rear-axle centre, speed, steering)
  // The trajectory to follow (the planner's chosen one); null or empty: stop where we are.
  const PlannedTrajectory* trajectory = nullptr;
  std::span<const Eigen::Vector2d> scan_points;  // world frame, at `now`
  std::span<const TrackedObstacle> obstacles;
  TimeNs obstacles_stamp = 0;
  std::span<const RobotState> robots;  // the other robots (the own id is skipped)
  RobotId self_id = 0;
  // The drives' state; null: no drives to supervise (the in-process harness drives the model
  // directly), read as ready and fault-free.
  const canopen::DriverStatus* driver = nullptr;
};

struct ControlOutput {
  vehicle::TrackingOutput tracking;  // what the controller asked for
  vehicle::AebDecision aeb;          // after the AEB
  SupervisedCommand command;         // what goes to the drives, and the mode
};

// What the AEB brakes for, for the agent's status and log (not per cycle: it allocates): the
// object that limits the TTC now, e.g. "AEB: robot 3, TTC 0.42 s", "AEB: scan point at (8.41,
// 3.72), TTC 0.35 s", "AEB: obstacle 2 at (4.10, 1.00), TTC 0.60 s", or "AEB: holding, no threat
// within the horizon" while it waits out its hold time; "" when the AEB is not braking.
// `inputs` must be the ones `aeb` was decided on (the threat's index points into their scan
// points, obstacles or robots).
std::string describe_aeb(const vehicle::AebDecision& aeb, const ControlInputs& inputs);

class Controller {
 public:
  // Errors: the vehicle, tracking or AEB options do not validate.
  static Result<Controller> create(const vehicle::VehicleOptions& vehicle,
                                   const vehicle::TrackingOptions& tracking = {},
                                   const vehicle::AebOptions& aeb = {});

  ControlOutput step(const ControlInputs& inputs);

  void reset() { aeb_.reset(); }

 private:
  Controller(vehicle::TrackingController tracking, vehicle::EmergencyBrake aeb)
      : tracking_(std::move(tracking)), aeb_(std::move(aeb)) {}

  vehicle::TrackingController tracking_;
  vehicle::EmergencyBrake aeb_;
  DriveSupervisor supervisor_;
  canopen::DriverStatus no_driver_;  // ready, no faults
};

}  // namespace react::agent
