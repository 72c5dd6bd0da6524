#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <limits>
#include <optional>
#include <span>
#include <string_view>

#include "react/core/ids.hpp"
#include "react/core/obstacles.hpp"
#include "react/core/result.hpp"
#include "react/core/robot_state.hpp"
#include "react/core/time.hpp"
#include "react/vehicle/bicycle_model.hpp"
#include "react/vehicle/options.hpp"

// Autonomous emergency braking, the ultimate safety fallback of paper Sec. IV-D (6): brakes when
// the time-to-collision (TTC) with obstacles or other robots falls under a threshold. It is
// independent of the planner: it reads only the robot's own state and command, its scan and the
// perception (tracked obstacles, the other robots' states), never a planned trajectory.
//
// Prediction (constant inputs over the horizon):
//  - the robot along an arc, curvature tan(delta) / L, at speed v_p: the measured speed or the
//    commanded one, whichever is larger in magnitude. Using the command means a robot that the
//    AEB has stopped stays stopped while the controller still wants to drive into the obstacle,
//    instead of releasing (TTC infinite at rest), accelerating and braking again. Two arcs: the
//    measured steering's and the commanded steering's (clamped to delta_max), and the TTC is the
//    lower of the two. The wheels are on their way from one to the other, and at rest only the
//    command says where the robot will go: with the measured arc alone, a robot stopped in front
//    of an obstacle could never turn away (its arc stays on the obstacle, at v_p = the commanded
//    speed), with the commanded arc alone a robot whose wheels still point at the obstacle would
//    be let go. Together with the steering passed through at rest (see Decision) the two arcs
//    meet once the wheels have turned, and the robot drives off;
//  - scan points: static, in the world frame (the agent transforms the scan with its pose);
//  - tracked obstacles: discs moving with constant velocity from their stamp;
//  - other robots: their body boxes along their own current arcs (same vehicle) from their stamp.
// Old states are not extrapolated: a robot state or the obstacles' stamp more than
// max_state_age_s from `now` (either way) is stale, its objects static at their last reported
// position, and counted in `stale`. A robot last heard from while turning would otherwise circle
// for ever in the prediction (false alarms whenever the circle crosses the ego), and obstacles
// whose stamp was left at its default 0 (an age of decades on system time) would be pushed
// kilometres away along their velocity and silently vanish. Static, they are still avoided when
// the ego drives at where they were, and never come at it. (Dropping robots whose states stopped
// coming altogether is the caller's job.)
//
// A scan point within mask_margin of a tracked obstacle or another robot at `now` belongs to it
// and is left to its motion model: otherwise the robot ahead in the same column, whose points
// look static, would trigger the AEB at every formation speed. Only fresh states (age <=
// max_mask_age_s) mask points; older ones are still predicted but hide nothing.
//
// Braking must help: a moving object (tracked obstacle, other robot) that reaches the robot at
// rest where it is now no more than step_s later than it reaches the robot on its predicted arc
// is no threat for the AEB. Braking cannot delay that contact (or by less than the sampling
// resolves), and a stopped robot with an obstacle coming from behind or the side would stay
// braked (the TTC only shrinks) until it is hit; getting out of the way is the planner's job.
// The step also covers a stopped robot whose controller creeps at a few mm/s about its stop
// plan: braking gains it milliseconds, and holding it would keep its planner from taking it out
// of the way (Aeb.BrakingThatDelaysTheContactByLessThanAStepCannotHelp). An object that comes
// head-on, or that the robot drives into, reaches the robot at rest later (or never) and stays a
// threat where that is more than a step later (a robot creeping at 3 cm/s at an obstacle
// arriving at 1 m/s gains 15 ms by braking: no threat); static scan points never reach a robot
// at rest.
//
// Collision test: the robot's body box (footprint.hpp) at the predicted pose against each
// object, sampled every step_s up to horizon_s. An object is a threat at time t when its
// clearance to the body falls below `margin` and is smaller than it is now: an object that does not
// come closer (beside the path, moving away, driving in parallel, or the robot at rest next to a
// wall) is never a threat, even inside the margin. TTC is the first time a threat reaches the
// margin, interpolated between samples (exact for clearances linear in time); +infinity if none
// within the horizon. Samples where an object cannot have closed in to the margin yet (its
// clearance shrinks at most at the two sides' fastest point speeds) are skipped, so far objects
// cost a few distance evaluations, not one per sample.
//
// Decision: brake when TTC < brake_ttc_s; release once TTC has stayed above release_ttc_s
// (>= brake_ttc_s) for min_hold_s of the caller's time. While braking the output command is a
// full-deceleration stop (VehicleCommand::emergency_stop). Its steering is held where it is while
// the robot moves (|v| > stopped_speed), so it stops on an arc that was predicted; once stopped it
// is the commanded steering (clamped): steering at rest does not move the robot, and it is how the
// wheels turn towards the way out that lets the AEB release.
//
// Bad input: a non-finite own state (or invalid options) is TTC 0, kInvalidInput: brake, the
// AEB cannot tell where the robot is going. A non-finite scan point, obstacle or robot state is
// skipped and counted in `ignored`, and so is an obstacle faster than kMaxObstacleSpeed (no
// tracker reports that; magnitudes like 1e200 would make the clearances and closing speeds
// infinite and the arithmetic on them undefined).
//
// Pure and deterministic (time is the caller's `now`); no allocation (the samples of the moving
// ego, reused for the second arc, and of the ego at rest, about 24 KB each, live on the stack).
namespace react::vehicle {

struct AebOptions {
  static constexpr int kMaxSamples = 500;  // ceil(horizon_s / step_s) must not exceed it

  // Brake under this TTC [s], > 0. Default 0.5: at v_max = 1 m/s the robot stops within
  // v_max tau_v + v_max^2 / (2 a_max) = 0.35 m (a drive reacting with its lag), i.e. 0.35 s of
  // travel, plus slack.
  double brake_ttc_s = 0.5;
  double release_ttc_s = 0.8;   // release above this TTC [s], >= brake_ttc_s; default 0.8
  double min_hold_s = 0.5;      // ... held for this long [s], >= 0; default 0.5
  double horizon_s = 1.5;       // prediction horizon [s], >= release_ttc_s; default 1.5
  double step_s = 0.02;         // sampling step [s], in (0, horizon_s]; default 0.02
  double margin = 0.03;         // clearance kept around the body [m], >= 0; default 0.03
  double mask_margin = 0.05;    // scan points this close to a known object are its [m], >= 0
  double max_mask_age_s = 0.2;  // states older than this mask no scan points [s], >= 0
  // States older than this are not extrapolated but static at their last position [s],
  // >= max_mask_age_s. Default 0.5: 10 periods of a 20 Hz state, and at most 0.5 m of motion
  // guessed at v_max.
  double max_state_age_s = 0.5;
  // At or below this |measured speed| the robot counts as stopped [m/s], >= 0: while braking
  // it gets the commanded steering. Default 0.02: an encoder's noise at rest, and under 1 cm of
  // travel while the steering turns lock to lock (2 delta_max / rate = 0.33 s).
  double stopped_speed = 0.02;
};

// Obstacles faster than this are not physical and are ignored (counted) [m/s].
inline constexpr double kMaxObstacleSpeed = 100.0;

// What the AEB sees in one cycle. Spans are not owned; they must outlive the call.
struct AebInputs {
  TimeNs now = 0;          // the caller's time of `ego` and `scan_points`
  VehicleState ego;        // the robot's own state
  VehicleCommand command;  // what the controller asks for (passed through when clear)
  std::span<const Eigen::Vector2d> scan_points;  // world frame, at `now`
  std::span<const TrackedObstacle> obstacles;    // positions at `obstacles_stamp`
  TimeNs obstacles_stamp = 0;                    // 0 (unset) reads as stale on system time
  std::span<const RobotState> robots;            // other robots, each at its own stamp
  std::optional<RobotId> self_id;                // a robot state with this id is the ego's: skipped
};

enum class ThreatKind { kNone, kInvalidInput, kScanPoint, kObstacle, kRobot };

std::string_view to_string(ThreatKind kind);

struct TimeToCollision {
  double ttc = std::numeric_limits<double>::infinity();  // [s]
  ThreatKind kind = ThreatKind::kNone;                   // what limits it
  std::size_t index = 0;    // its index in scan_points, obstacles or robots
  std::size_t ignored = 0;  // non-finite or non-physical inputs skipped
  std::size_t stale = 0;    // robot states and obstacles older than max_state_age_s (static)
  // A moving object's threat was left out: it reaches the ego at rest no more than step_s later
  // than the moving ego, braking cannot help (see "Braking must help" above).
  bool braking_cannot_help = false;
};

// The TTC of `inputs` (see above). Invalid `vehicle` or `options` give TTC 0, kInvalidInput.
TimeToCollision time_to_collision(const AebInputs& inputs, const VehicleOptions& vehicle,
                                  const AebOptions& options);

struct AebDecision {
  bool braking = false;
  bool engaged = false;  // braking started in this update
  TimeToCollision ttc;
  VehicleCommand command;  // the input command, or the emergency stop while braking (see above)
};

// An error naming the first option that breaks its rule, else true.
react::Result<bool> validate(const AebOptions& options);

// The AEB's state machine (braking or not, and since when the way has been clear).
class EmergencyBrake {
 public:
  // An error if `vehicle` does not validate or an option breaks its rule.
  static react::Result<EmergencyBrake> create(const VehicleOptions& vehicle,
                                              const AebOptions& options = {});

  AebDecision update(const AebInputs& inputs);

  bool braking() const { return braking_; }
  void reset();

 private:
  EmergencyBrake(const VehicleOptions& vehicle, const AebOptions& options)
      : vehicle_(vehicle), options_(options) {}

  VehicleOptions vehicle_;
  AebOptions options_;
  bool braking_ = false;
  std::optional<TimeNs> clear_since_;  // while braking: start of the current clear stretch
};

}  // namespace react::vehicle
