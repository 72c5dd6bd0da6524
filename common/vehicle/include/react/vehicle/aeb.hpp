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
//  - the robot along its current arc, curvature tan(delta) / L, at speed v_p: the measured speed
//    or the commanded one, whichever is larger in magnitude. Using the command means a robot
//    that the AEB has stopped stays stopped while the controller still wants to drive into the
//    obstacle, instead of releasing (TTC infinite at rest), accelerating and braking again;
//  - scan points: static, in the world frame (the agent transforms the scan with its pose);
//  - tracked obstacles: discs moving with constant velocity from their stamp;
//  - other robots: their body boxes along their own current arcs (same vehicle) from their stamp,
//    however old it is (dropping robots whose states stopped coming is the caller's job).
// A scan point within mask_margin of a tracked obstacle or another robot at `now` belongs to it
// and is left to its motion model: otherwise the robot ahead in the same column, whose points
// look static, would trigger the AEB at every formation speed. Only fresh states (age <=
// max_mask_age_s) mask points; stale ones are still predicted but hide nothing.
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
// full-deceleration stop (VehicleCommand::emergency_stop) with the steering held, so the robot
// stops on the arc that was predicted.
//
// Bad input: a non-finite own state (or invalid options) is TTC 0, kInvalidInput: brake, the
// AEB cannot tell where the robot is going. A non-finite scan point, obstacle or robot state is
// skipped and counted in `ignored`.
//
// Pure and deterministic (time is the caller's `now`); no allocation (the samples, about 24 KB,
// live on the stack).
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
};

// What the AEB sees in one cycle. Spans are not owned; they must outlive the call.
struct AebInputs {
  TimeNs now = 0;          // the caller's time of `ego` and `scan_points`
  VehicleState ego;        // the robot's own state
  VehicleCommand command;  // what the controller asks for (passed through when clear)
  std::span<const Eigen::Vector2d> scan_points;  // world frame, at `now`
  std::span<const TrackedObstacle> obstacles;    // positions at `obstacles_stamp`
  TimeNs obstacles_stamp = 0;
  std::span<const RobotState> robots;  // other robots, each at its own stamp
  std::optional<RobotId> self_id;      // a robot state with this id is the ego's: skipped
};

enum class ThreatKind { kNone, kInvalidInput, kScanPoint, kObstacle, kRobot };

std::string_view to_string(ThreatKind kind);

struct TimeToCollision {
  double ttc = std::numeric_limits<double>::infinity();  // [s]
  ThreatKind kind = ThreatKind::kNone;                   // what limits it
  std::size_t index = 0;    // its index in scan_points, obstacles or robots
  std::size_t ignored = 0;  // non-finite inputs skipped
};

// The TTC of `inputs` (see above). Invalid `vehicle` or `options` give TTC 0, kInvalidInput.
TimeToCollision time_to_collision(const AebInputs& inputs, const VehicleOptions& vehicle,
                                  const AebOptions& options);

struct AebDecision {
  bool braking = false;
  bool engaged = false;  // braking started in this update
  TimeToCollision ttc;
  VehicleCommand command;  // the input command, or the emergency stop while braking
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
