#include "react/agent/formation_planner.hpp"

#include <cmath>
#include <string>

namespace react::agent {

void flat_derivatives(const vehicle::VehicleState& s, double wheelbase, Eigen::Vector2d& v,
                      Eigen::Vector2d& a) {
  const Eigen::Vector2d t(std::cos(s.pose.heading), std::sin(s.pose.heading));
  const Eigen::Vector2d n(-t.y(), t.x());
  const double kappa = std::tan(s.steering) / wheelbase;
  v = s.speed * t;
  a = s.acceleration * t + s.speed * s.speed * kappa * n;
}

Result<FormationPlanner> FormationPlanner::create(const planning::RobotPlannerOptions& options,
                                                  double wheelbase) {
  if (!(std::isfinite(wheelbase) && wheelbase > 0.0)) {
    return Error{"agent: wheelbase must be > 0, got " + std::to_string(wheelbase)};
  }
  try {
    return FormationPlanner(std::make_unique<planning::RobotPlanner>(options), wheelbase);
  } catch (const std::exception& e) {
    return Error{"agent: robot " + std::to_string(options.robot_id) + ": " + e.what()};
  }
}

Result<bool> FormationPlanner::set_formation(const Formation& formation) {
  if (formation_ && formation.id <= formation_->id()) return false;
  Result<formation::MovingFormation> moving = formation::MovingFormation::create(formation);
  if (!moving.ok()) return moving.error();
  if (!moving->slot_index(robot_id())) {
    return Error{"agent: robot " + std::to_string(robot_id()) + " has no slot in formation " +
                 std::to_string(formation.id)};
  }
  formation_ = std::move(moving).value();
  seed_pending_ = true;
  return true;
}

Result<PlannedTrajectory> FormationPlanner::stop(const vehicle::VehicleState& state, TimeNs at,
                                                 TimeNs now, double deceleration) {
  Eigen::Vector2d velocity, acceleration;
  flat_derivatives(state, wheelbase_, velocity, acceleration);
  Result<PlannedTrajectory> stop =
      planner_->stop(state.pose.position, velocity, acceleration, at, now, deceleration);
  if (stop.ok() && formation_) stop.value().formation_id = formation_->id();
  return stop;
}

void FormationPlanner::give_way(const formation::MovingFormation& f, std::size_t slot,
                                const Eigen::Vector2d& position, TimeNs now) {
  const planning::RobotPlannerOptions& o = planner_->options();
  rooms_.assign(others_.size(), 0.0);
  if (o.give_way_room <= 0.0) return;
  const bool settled = (position - f.slot_position(slot, now)).norm() <= o.give_way_distance;
  for (std::size_t l = 0; l < others_.size(); ++l) {
    const PlannedTrajectory& other = others_[l];
    const std::optional<std::size_t> k = f.slot_index(other.robot_id);
    if (!k || other.pieces.empty() ||
        (other.position_at(now) - f.slot_position(*k, now)).norm() <= o.give_way_distance) {
      held_.erase(other.robot_id);
      continue;
    }
    const auto it = held_.try_emplace(other.robot_id, Held{now, false}).first;
    Held& held = it->second;
    if (!held.given) {
      if (other.velocity_at(now).norm() >= o.safety.curvature_min_speed) {
        held_.erase(it);
        continue;
      }
      if (now - held.since < from_seconds(o.give_way_after_s)) continue;
      held.given = true;
    }
    if (settled) rooms_[l] = o.give_way_room;
  }
}

void FormationPlanner::wait_for_slot(planning::PlannerInput& input) const {
  const planning::RobotPlannerOptions& o = planner_->options();
  const Eigen::Vector2d facing(std::cos(input.heading), std::sin(input.heading));
  const Eigen::Vector2d to_goal = input.goal_position - input.position;
  const bool slot_comes = input.goal_velocity.norm() >= o.safety.curvature_min_speed &&
                          to_goal.dot(input.goal_velocity) < 0.0;
  if (!slot_comes || !(to_goal.dot(facing) < 0.0)) return;
  // Where it stops braking at half the deceleration it may plan with: v |v| / a_max on.
  input.goal_position =
      input.position + input.velocity * (input.velocity.norm() / o.max_acceleration);
  input.goal_velocity.setZero();
}

Result<planning::PlannerOutput> FormationPlanner::plan(const PlanningInputs& in) {
  if (!formation_) return Error{"agent: no formation yet"};
  const formation::MovingFormation& f = *formation_;
  const std::size_t slot = *f.slot_index(robot_id());

  others_.assign(in.others.begin(), in.others.end());
  by_slot_.assign(f.formation().slots.size(), nullptr);
  for (const PlannedTrajectory& other : others_) {
    if (const auto k = f.slot_index(other.robot_id); k && other.robot_id != robot_id()) {
      by_slot_[*k] = &other;
    }
  }

  give_way(f, slot, in.state.pose.position, in.now);

  const TimeNs goal_time = in.now + from_seconds(planner_->options().horizon_s);
  planning::PlannerInput input;
  input.now = in.now;
  input.position = in.state.pose.position;
  input.heading = in.state.pose.heading;
  flat_derivatives(in.state, wheelbase_, input.velocity, input.acceleration);
  input.goal_position = f.slot_position(slot, goal_time);
  input.goal_velocity = f.slot_velocity(goal_time);
  wait_for_slot(input);
  input.others = &others_;
  input.others_room = rooms_;
  input.static_points = in.static_points;
  if (in.obstacles != nullptr) {
    input.obstacles = &in.obstacles->obstacles;
    input.obstacles_stamp = in.obstacles->stamp;
  }
  input.formation_offsets = &f.offsets();
  input.formation_index = static_cast<int>(slot);
  input.formation_trajectories = by_slot_;
  if (seed_pending_) {
    for (const SeedPath& seed : f.formation().seed_paths) {
      if (seed.robot_id == robot_id() && seed.waypoints.size() > 1) {
        input.seed_path = &seed.waypoints;
        input.seed_step_s = f.formation().seed_step;
      }
    }
    seed_pending_ = false;
  }
  Result<planning::PlannerOutput> out = planner_->plan(input);
  if (!out.ok()) return out;
  planning::PlannerOutput output = std::move(out).value();
  output.plan.trajectory.formation_id = f.id();
  return output;
}

}  // namespace react::agent
