#pragma once

#include <Eigen/Core>
#include <map>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "react/core/formation.hpp"
#include "react/core/obstacles.hpp"
#include "react/core/result.hpp"
#include "react/core/trajectory.hpp"
#include "react/formation/moving_formation.hpp"
#include "react/planning/planner.hpp"
#include "react/vehicle/bicycle_model.hpp"

// The agent's 20 Hz planning step around planning::RobotPlanner (DESIGN: "keeps the latest
// formation ... runs JSTP"): it holds the formation the manager published and turns the latest
// snapshot of the robot's inputs into the planner's input, the same way in the process (over
// DDS) and in the in-process harness:
//  - goal: the robot's slot at now + horizon, moving with the virtual centre (paper Sec. IV-C);
//  - initial (p, v, a) from the measured state through the bicycle model's flatness;
//  - P_form over the slots of the formation, with the others' latest trajectories by slot;
//  - after a new formation, the first cycle seeds the optimisation with the robot's TCF-R2T
//    path (paper Sec. III);
//  - a robot at its slot gives way to one held off its own (RobotPlannerOptions::give_way_*);
//  - a robot ahead of its slot waits for it rather than backing up to it: where the slot at the
//    end of the horizon is still behind the robot (the robot facing away from it) and moving
//    towards it, the goal is where the robot stops, at rest. A car-like robot that backs up a
//    long way turns round on its path and ends up chasing its slot in reverse, at the
//    controller's reverse speed (FormationPlanner.ARobotAheadOfItsSlotWaitsForIt).
//
// Pure: the caller passes time and inputs. Not thread-safe (one per robot).
namespace react::agent {

// One cycle's snapshot. Spans and pointers are not owned; null = none.
struct PlanningInputs {
  TimeNs now = 0;
  vehicle::VehicleState state;                // own, measured, at `now`
  std::span<const PlannedTrajectory> others;  // the other robots' latest plans (own skipped)
  const std::vector<Eigen::Vector2d>* static_points = nullptr;  // scan returns, world frame
  const TrackedObstacles* obstacles = nullptr;
};

class FormationPlanner {
 public:
  // wheelbase: the vehicle's L (for the initial acceleration). Errors: the planner refuses its
  // options, L not > 0.
  static Result<FormationPlanner> create(const planning::RobotPlannerOptions& options,
                                         double wheelbase);

  // A formation from react/formation. Returns true if it is now the one followed, false if it
  // is not newer than the current one (ignored). Errors (current one kept): the robot has no
  // slot in it, its reference is unusable.
  Result<bool> set_formation(const Formation& formation);
  const std::optional<formation::MovingFormation>& formation() const { return formation_; }

  // One planning cycle. Errors: no formation yet, or the planner refused the input (non-finite
  // state). A failed solve is not an error (the output carries the safety fallback).
  Result<planning::PlannerOutput> plan(const PlanningInputs& inputs);

  // The plan while the robot does not drive its plans (the agent in mode starting, fault or
  // braking): braking from `state`, measured at time `at`, to rest at `deceleration`, then standing
  // (planning::RobotPlanner::stop), in the current formation. Errors: a non-finite state, `at`
  // after `now`, a deceleration not finite and > 0.
  Result<PlannedTrajectory> stop(const vehicle::VehicleState& state, TimeNs at, TimeNs now,
                                 double deceleration);

  RobotId robot_id() const { return planner_->options().robot_id; }
  const planning::RobotPlanner& planner() const { return *planner_; }

 private:
  FormationPlanner(std::unique_ptr<planning::RobotPlanner> planner, double wheelbase)
      : planner_(std::move(planner)), wheelbase_(wheelbase) {}

  // rooms_[l]: the room this robot gives others_[l] (RobotPlannerOptions::give_way_*):
  // give_way_room where this robot is at its slot and others_[l] has been held off its own
  // (at rest off it for give_way_after_s, and not at it since), else 0.
  void give_way(const formation::MovingFormation& f, std::size_t slot,
                const Eigen::Vector2d& position, TimeNs now);
  // Replaces input's goal by where the robot stops where it is ahead of a slot coming at it
  // (see above).
  void wait_for_slot(planning::PlannerInput& input) const;

  std::unique_ptr<planning::RobotPlanner> planner_;  // held by pointer: not movable
  double wheelbase_;
  std::optional<formation::MovingFormation> formation_;
  bool seed_pending_ = false;
  // Reused from cycle to cycle.
  std::vector<PlannedTrajectory> others_;
  std::vector<const PlannedTrajectory*> by_slot_;
  std::vector<double> rooms_;
  // Others off their slots (give_way): at rest since `since`, or, once that lasted
  // give_way_after_s, `given` room until at the slot (a robot without a slot is forgotten).
  struct Held {
    TimeNs since = 0;
    bool given = false;
  };
  std::map<RobotId, Held> held_;
};

// The flat outputs' derivatives at a measured state: v along the heading, a = v' t + v^2 kappa n
// with kappa = tan(delta) / L.
void flat_derivatives(const vehicle::VehicleState& state, double wheelbase, Eigen::Vector2d& v,
                      Eigen::Vector2d& a);

}  // namespace react::agent
