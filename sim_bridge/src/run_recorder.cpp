#include "react/sim/run_recorder.hpp"

#include <algorithm>
#include <cmath>

#include "react/vehicle/footprint.hpp"

namespace react::sim {
namespace {

std::array<Eigen::Vector2d, 4> corners_of(const vehicle::OrientedBox& box) {
  const Eigen::Vector2d along(std::cos(box.heading), std::sin(box.heading));
  const Eigen::Vector2d across(-along.y(), along.x());
  const Eigen::Vector2d l = box.half_length * along;
  const Eigen::Vector2d w = box.half_width * across;
  return {box.center - l + w, box.center - l - w, box.center + l - w, box.center + l + w};
}

}  // namespace

RunRecorder::RunRecorder(const RunRecorderOptions& options, const config::ScenarioConfig& scenario,
                         const OccupancyGrid& grid, TimeNs start)
    : options_(options), start_(start) {
  record_.scenario = scenario.name;
  record_.grid = grid;
  record_.route = scenario.route.waypoints;
  record_.goal = scenario.goal.position;
  record_.goal_tolerance = scenario.goal.tolerance;
  record_.snapshot_period_s = options.snapshot_period_s;
}

void RunRecorder::formation_changed(TimeNs now) {
  record_.formation_change_times_s.push_back(to_seconds(now - start_));
}

void RunRecorder::add_step(TimeNs now, std::span<const RobotState> robots,
                           const std::map<RobotId, RobotActivity>& activity,
                           const formation::MovingFormation* formation,
                           const TrackedObstacles& obstacles,
                           std::optional<double> formation_error) {
  if (formation_error)
    record_.formation_error.push_back({to_seconds(now - start_), *formation_error});
  if (!snapshot_due(now)) return;
  last_snapshot_ = now;

  render::Snapshot snapshot;
  snapshot.time = now - start_;
  snapshot.obstacles = obstacles.obstacles;
  snapshot.formation_error = formation_error.value_or(0.0);
  if (formation != nullptr) {
    snapshot.formation_id = formation->id();
    snapshot.columns = formation->formation().columns;
    snapshot.centre = formation->route().pose_at(now).position;
  }
  const TimeNs plan_step = from_seconds(options_.plan_sample_step_s);
  for (const RobotState& state : robots) {
    render::RobotSnapshot robot;
    robot.id = state.robot_id;
    robot.position = state.pose.position;
    robot.heading = state.pose.heading;
    robot.corners = corners_of(vehicle::footprint_at(state.pose, options_.vehicle));
    if (formation != nullptr) {
      if (const auto slot = formation->slot_index(state.robot_id)) {
        robot.has_slot = true;
        robot.slot = formation->slot_position(*slot, now);
      }
    }
    if (const auto it = activity.find(state.robot_id); it != activity.end()) {
      robot.aeb = it->second.aeb;
      robot.fault = it->second.fault;
      const PlannedTrajectory* plan = it->second.plan;
      if (plan != nullptr && !plan->pieces.empty() && plan->end_time() > now) {
        for (TimeNs t = std::max(now, plan->start_time); t < plan->end_time(); t += plan_step) {
          robot.plan.push_back(plan->position_at(t));
        }
        robot.plan.push_back(plan->position_at(plan->end_time()));
      }
    }
    snapshot.robots.push_back(std::move(robot));
  }
  record_.snapshots.push_back(std::move(snapshot));
}

}  // namespace react::sim
