#include "react/config/planner_options.hpp"

namespace react::config {

planning::RobotPlannerOptions robot_planner_options(const PlannerConfig& planner,
                                                    const VehicleConfig& vehicle,
                                                    RobotId robot_id) {
  planning::RobotPlannerOptions options;
  options.robot_id = robot_id;
  options.pieces = planner.horizon.pieces;
  options.horizon_s = planner.horizon.duration_s;
  options.samples_per_piece = planner.horizon.samples_per_piece;

  options.weights.inter = planner.weights.inter;
  options.weights.obs = planner.weights.obs;
  options.weights.dyn = planner.weights.dyn;
  options.weights.form = planner.weights.form;
  options.weights.ctrl = planner.weights.ctrl;
  options.weights.time = planner.weights.time;

  options.d_thr_wmr = planner.collision.d_thr_wmr;
  options.d_thr_obs = planner.collision.d_thr_obs;
  options.inter_robot_b = planner.collision.inter_robot_b;
  options.formation.a = planner.formation.a;
  options.formation.kind = planner.formation.laplacian;
  options.formation_neighbours = planner.formation.neighbours;

  options.max_speed = vehicle.limits.max_speed;
  options.max_acceleration = vehicle.limits.max_acceleration;
  options.max_curvature = vehicle.max_curvature();

  options.solver.max_iterations = planner.solver.max_iterations;
  options.solver.time_cap_s = planner.solver.time_cap_ms / 1000.0;
  options.solver.function_tolerance = planner.solver.function_tolerance;
  options.solver.gradient_tolerance = planner.solver.gradient_tolerance;
  options.solver.lbfgs_memory = planner.solver.lbfgs_memory;

  options.safety.max_speed = vehicle.limits.max_speed;
  options.safety.max_acceleration = vehicle.limits.max_acceleration;
  options.safety.max_curvature = vehicle.max_curvature();
  options.safety.min_robot_distance = planner.collision.d_thr_wmr;
  options.safety.min_obstacle_clearance = planner.collision.d_thr_obs;
  options.safety.check_step_s = planner.safety.check_step_s;
  options.safety.check_horizon_s = planner.safety.check_horizon_s;
  options.safety.severity_time_s = planner.safety.severity_time_s;
  options.safety.obstacle_horizon_s = planner.safety.obstacle_horizon_s;
  options.continuity_tolerance = planner.continuity_tolerance_mps;
  options.max_slow_down = planner.recovery.max_slow_down;
  options.back_out_after_s = planner.recovery.back_out_after_s;
  options.back_out_distance = planner.recovery.back_out_distance_m;
  options.back_out_speed = planner.recovery.back_out_speed_mps;
  options.turn_around_distance = planner.recovery.turn_around_distance_m;
  options.turn_around_after_s = planner.recovery.turn_around_after_s;
  options.turn_around_speed = planner.recovery.turn_around_speed_mps;
  options.give_way_distance = planner.give_way.distance_m;
  options.give_way_room = planner.give_way.room_m;
  options.give_way_after_s = planner.give_way.after_s;
  return options;
}

planning::PlanPublicationOptions plan_publication_options(const PlannerConfig& planner) {
  planning::PlanPublicationOptions options;
  options.tolerance_m = planner.publication.tolerance_m;
  options.window_s = planner.publication.window_s;
  options.max_interval_s = planner.publication.max_interval_s;
  return options;
}

}  // namespace react::config
