#pragma once

#include "react/core/geometry.hpp"
#include "react/core/result.hpp"
#include "react/core/robot_state.hpp"
#include "react/vehicle/options.hpp"

// Kinematic bicycle model of an Ackermann robot (paper Sec. IV-B), reference point at the
// rear-axle centre:
//   x' = v cos(theta),  y' = v sin(theta),  theta' = v tan(delta) / L,
// driven through two actuators, each a first-order lag on its command with a rate limit,
//   v'     = clamp((v_cmd - v) / tau_v, +-a_max),               v_cmd clamped to +-v_max,
//   delta' = clamp((delta_cmd - delta) / tau_delta, +-rate_max), delta_cmd clamped to +-delta_max
// (tau = 0: a pure rate limiter that reaches the command as fast as the limit allows).
//
// Integration over a fixed step dt with the command held (zero-order hold). Each actuator has a
// closed-form solution for a constant command (a ramp at the rate limit while the lag would
// exceed it, then an exponential), so v(t) and delta(t) are exact whatever dt is, and they never
// leave their limits. The pose is integrated with classical RK4 on those exact inputs, over
// sub-intervals split where an actuator leaves its ramp (the inputs' derivative jumps there) and
// no longer than max_substep_s: fourth order in the sub-interval length.
//
// Pure, deterministic, no allocation.
namespace react::vehicle {

// The state the model integrates. Same meaning as react::RobotState's fields.
struct VehicleState {
  Pose2 pose;                 // rear-axle centre, world frame
  double speed = 0.0;         // signed longitudinal speed v [m/s]
  double steering = 0.0;      // front-wheel steering angle delta [rad], positive left
  double acceleration = 0.0;  // v' at the end of the last step [m/s^2]; an output, not read
};

// What the controller (or the AEB) asks of the drives.
struct VehicleCommand {
  double speed = 0.0;     // commanded longitudinal speed [m/s]
  double steering = 0.0;  // commanded steering angle [rad]
  // Stop at full deceleration now (the AEB's override): the speed goes to 0 at a_max, without
  // the lag; `speed` is ignored. How a drive does it is its driver's business (the CiA 402
  // driver chooses; this is not CiA 402 Quick Stop, which needs re-enabling to leave): clearing
  // the flag resumes normal commands at once.
  bool emergency_stop = false;
};

VehicleState from_robot_state(const RobotState& state);
// Writes pose, speed, acceleration and steering; ids and stamps stay as they are.
void assign_to(const VehicleState& state, RobotState& out);

struct IntegrationOptions {
  // Shortest max_substep_s accepted [s]: kMaxStep / kMinSubstep = 1e7 sub-intervals at most,
  // far from int overflow in the step count (and far more than any accuracy needs).
  static constexpr double kMinSubstep = 1e-6;

  double max_substep_s = 0.005;  // longest RK4 sub-interval [s], >= kMinSubstep; default 5 ms
};

class BicycleModel {
 public:
  static constexpr double kMaxStep = 10.0;  // longest step [s] (a step is a control period)

  // An error if `vehicle` does not validate or max_substep_s is not finite and >= kMinSubstep.
  static react::Result<BicycleModel> create(const VehicleOptions& vehicle,
                                            const IntegrationOptions& integration = {});

  // The state after `dt` seconds with `command` held.
  //  - dt must be in (0, kMaxStep], the state's pose, speed and steering finite: else an error.
  //  - A speed or steering outside its limit is first clamped into it (a measured state can be).
  //  - A non-finite commanded speed is read as a stop (target 0 with the normal lag), a
  //    non-finite commanded steering as "hold the current angle": a broken command must stop
  //    the robot, not crash the model.
  react::Result<VehicleState> step(const VehicleState& state, const VehicleCommand& command,
                                   double dt) const;

  const VehicleOptions& options() const { return vehicle_; }

 private:
  BicycleModel(const VehicleOptions& vehicle, const IntegrationOptions& integration)
      : vehicle_(vehicle), integration_(integration) {}

  VehicleOptions vehicle_;
  IntegrationOptions integration_;
};

}  // namespace react::vehicle
