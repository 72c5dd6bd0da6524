#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "react/core/obstacles.hpp"
#include "react/core/result.hpp"
#include "react/core/time.hpp"
#include "react/core/trajectory.hpp"

// Explicit safety verification of a planned trajectory (paper Sec. IV-D (4)): the optimiser's
// penalties are soft, so its result is sampled densely against the other robots' trajectories,
// the obstacles and the limits before it is used. If it fails, the previous trajectory is kept
// while it is still safe, else a braking trajectory is returned; the caller learns which.
namespace react::planning {

struct SafetyLimits {
  double max_speed = 1.0;            // [m/s]
  double max_acceleration = 2.0;     // [m/s^2]
  double max_curvature = 3.642;      // [1/m], tan(delta_max) / L = tan(0.5) / 0.15
  double tolerance = 0.05;           // relative slack on the three limits (the penalties are soft)
  double min_robot_distance = 0.25;  // [m] between robot reference points
  double min_obstacle_clearance = 0.15;  // [m] from an obstacle point or an obstacle's disc
  // How much closer than where it starts a trajectory may come to the static points when it
  // starts (nearly) within min_obstacle_clearance of them [m], >= 0 (check_trajectory).
  // Default 0.001: a robot at rest 2.2 mm inside the clearance of an obstacle had every
  // candidate refused for coming 22 nm closer to it in the first 0.02 s, and stood there for
  // the rest of the run (obstacle_rich from a perturbed start, 2026-12-22). A plan may thus
  // take a robot at most this much deeper per planning cycle, against P_obs, which pushes it
  // out. Other robots and tracked obstacles get no such tolerance: they can come at the robot
  // themselves (with 1 mm for them too, two robots in obstacle_rich ended 0.27 m apart, one
  // held by its AEB for 33 s).
  double static_approach_tolerance = 0.001;
  double check_step_s = 0.02;  // [s] sampling step, > 0
  // How far ahead of `from` a trajectory is checked [s]; 0 = to its end. The plan is replaced
  // every planning cycle and its later part is checked again, against fresher predictions,
  // before it is reached: a limit the optimiser left soft in the trajectory's tail 6 s ahead,
  // or a prediction of another robot's plan (which that robot replans too), should not make a
  // robot brake now. (Checking the tracked obstacles to the end instead made the crossing
  // obstacle of scenario transition hit a robot that braked in its way.)
  double check_horizon_s = 0.0;
  // How far ahead of `from` the tracked obstacles are checked [s], >= 0; 0 or less than
  // check_horizon_s: as far as the rest. Beyond check_horizon_s only they are: they come at the
  // robot whatever it plans, so a plan that stands (kept, or braking) in the way of one that
  // reaches it later than the check horizon is unsafe now, while it can still get out of the way.
  // A trajectory holds its last point beyond its end.
  double obstacle_horizon_s = 0.0;
  double curvature_min_speed = 0.05;  // [m/s]; below it curvature is not checked (undefined)
  // clearance_severity's time offset [s], > 0: a clearance broken now weighs as much as one
  // broken (1 + t / severity_time_s) times as deep t from now. Default 0.5: the time a stop
  // from full speed takes.
  double severity_time_s = 0.5;
};

// What the trajectory is checked against. Pointers are not owned and may be null (= none).
struct SafetyEnvironment {
  const std::vector<PlannedTrajectory>* others = nullptr;       // other robots' latest plans
  const std::vector<Eigen::Vector2d>* static_points = nullptr;  // local obstacle points
  const std::vector<TrackedObstacle>* obstacles = nullptr;      // dynamic, constant velocity
  TimeNs obstacles_stamp = 0;                                   // time of the obstacles' positions
};

enum class Violation {
  kNone,
  kNonFinite,
  kRobotDistance,
  kObstacleClearance,        // a static point
  kMovingObstacleClearance,  // a tracked obstacle
  kSpeed,
  kAcceleration,
  kCurvature,
};

std::string_view to_string(Violation violation);

struct SafetyReport {
  Violation violation = Violation::kNone;
  TimeNs time = 0;     // absolute time of the first violation
  double value = 0.0;  // the offending distance, speed, acceleration or curvature
  double limit = 0.0;  // what it had to respect
  bool ok() const { return violation == Violation::kNone; }
};

// Samples `trajectory` from max(from, its start) to its end every check_step_s and reports the
// first violation. An empty trajectory is kNonFinite at `from`. A clearance under its limit is
// a violation only if it is also under what it was where the span begins: for another robot or
// a tracked obstacle its own clearance there, for a static point the nearest static point's
// distance there less static_approach_tolerance (the points sample obstacle surfaces: a robot
// inside the clearance may drive along a surface, past points that come closer than they were).
SafetyReport check_trajectory(const PlannedTrajectory& trajectory, TimeNs from,
                              const SafetyEnvironment& environment, const SafetyLimits& limits);

// How severely `trajectory` breaks the clearances over the span check_trajectory samples
// [m/s]: the largest (min(limit, d_begin) - d) / (t - begin + severity_time_s) over its samples
// t and over the other robots, static points and tracked obstacles, where d is a clearance under
// its limit and d_begin the same clearance at the span's start `begin` (a trajectory that starts
// too close is measured from where it starts; for a static point, the nearest one's distance
// there, as in check_trajectory but without static_approach_tolerance). How deep, over how soon: a
// stop in the way of an obstacle that will hit the robot is far more severe than squeezing past it,
// and running into a wall now more than creeping up to it. 0 when every clearance is kept,
// +infinity for an empty or non-finite trajectory. The speed, acceleration and curvature limits are
// not part of it.
double clearance_severity(const PlannedTrajectory& trajectory, TimeNs from,
                          const SafetyEnvironment& environment, const SafetyLimits& limits);

// How unsafe a trajectory is, the measure choose_safe_trajectory ranks plans by: first how
// severely its clearances break, the largest (depth, as in clearance_severity) / (t - begin +
// severity_time_s) over check_horizon_s for everything and over obstacle_horizon_s for the
// tracked obstacles [m/s]; then, between equal clearances, how far it exceeds the speed,
// acceleration or curvature limit beyond the tolerance, the largest relative excess / (t -
// begin + severity_time_s) [1/s]. A limit is what the drives can follow, not a collision: a
// candidate 6 % over the curvature limit wins over standing in an obstacle's way, and loses to
// a kept plan that is safe.
struct Unsafety {
  double clearance = 0.0;  // [m/s]
  double limits = 0.0;     // [1/s]
  bool zero() const { return clearance == 0.0 && limits == 0.0; }
  // Strictly less unsafe (to within 1e-9 of each).
  bool less_than(const Unsafety& other) const;
};

// Zero exactly when the trajectory passes check_trajectory and no tracked obstacle breaks its
// clearance within obstacle_horizon_s; an empty or non-finite trajectory is +infinity in both.
Unsafety unsafety(const PlannedTrajectory& trajectory, TimeNs from,
                  const SafetyEnvironment& environment, const SafetyLimits& limits);

// A rest-to-rest quintic from `from` to `to` over `duration` [s] (> 0), starting at `now`, then
// standing at `to` for hold_s [s] (if > 0): its peak speed is 1.875 |to - from| / duration, its
// peak acceleration 5.774 |to - from| / duration^2.
PlannedTrajectory rest_to_rest_trajectory(const Eigen::Vector2d& from, const Eigen::Vector2d& to,
                                          double duration, TimeNs now, double hold_s = 0.0);

// From rest at `from` facing `heading`, forward on the circular arc of `radius` [m] (> 0) turning
// left (turn > 0) or right (turn < 0) by |turn| [rad], rest to rest with a quintic arc-length
// profile over `duration` [s] (> 0): peak speed 1.875 |turn| radius / duration, tangential
// acceleration at most 5.774 |turn| radius / duration^2, then standing at its end for hold_s [s]
// (if > 0). `pieces` (in [1, 32]) quintics match the arc's position, velocity and acceleration
// at their ends (safety_test.cpp: ArcTrajectory.FollowsTheCircleFromRestToRest).
PlannedTrajectory arc_trajectory(const Eigen::Vector2d& from, double heading, double radius,
                                 double turn, double duration, TimeNs now, double hold_s = 0.0,
                                 int pieces = 8);

// A single quintic from the current state (p, v, a) to rest, straight along the current
// velocity, decelerating within max_deceleration: the fallback when nothing else is safe. With
// hold_s > 0 a second piece stands still there for hold_s [s], so that checks, and the other
// robots, see the robot stand after the stop (choose_safe_trajectory holds it for the check
// horizon).
PlannedTrajectory braking_trajectory(const Eigen::Vector2d& position,
                                     const Eigen::Vector2d& velocity,
                                     const Eigen::Vector2d& acceleration, TimeNs now,
                                     double max_deceleration, double hold_s = 0.0);

// Which plan a cycle chose: of the candidate, the previous plan (while it runs) and braking, the
// one with the least unsafety(); on a tie the first of that order. A robot in the way of an
// obstacle coming at it thus takes a candidate that misses a clearance by millimetres over
// standing where it will be hit (safety_test.cpp: HeadOnObstacle...).
enum class PlanOutcome {
  kOptimized,     // the candidate, which passed the check
  kKeptPrevious,  // the previous trajectory
  // Braking to rest, then standing: the stop is measured against everything, the standing
  // against the tracked obstacles (other robots plan round a standing robot, obstacles do not).
  kBraking,
  kLeastUnsafe,  // the candidate, which failed the check but was the least unsafe
  // A plan out of a tracked obstacle's way, less unsafe than all three (RobotPlanner: the robot
  // stands in the way of an obstacle coming at it).
  kYield,
  // Backing straight up, the robot held at rest (RobotPlannerOptions::back_out_after_s).
  kBackOut,
  // The candidate slowed down in time, which passes (RobotPlannerOptions::max_slow_down).
  kSlowed,
  // Braking, then turning round forward to face the goal behind the robot
  // (RobotPlannerOptions::turn_around_distance).
  kTurnAround,
};

struct SafePlan {
  PlannedTrajectory trajectory;
  PlanOutcome outcome = PlanOutcome::kOptimized;
  SafetyReport candidate_report;  // why the candidate was rejected, if it was
  Unsafety unsafety;              // the chosen trajectory's
};

// The safety decision of one planning cycle.
SafePlan choose_safe_trajectory(const PlannedTrajectory& candidate,
                                const std::optional<PlannedTrajectory>& previous,
                                const Eigen::Vector2d& position, const Eigen::Vector2d& velocity,
                                const Eigen::Vector2d& acceleration, TimeNs now,
                                const SafetyEnvironment& environment, const SafetyLimits& limits);

}  // namespace react::planning
