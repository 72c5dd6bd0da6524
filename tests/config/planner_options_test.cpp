// planner.yaml + vehicle.yaml -> RobotPlannerOptions: every key reaches the planner, and the
// example files give the planner's own defaults.

#include "react/config/planner_options.hpp"

#include <gtest/gtest.h>

#include <filesystem>

#include "react/config/vehicle_options.hpp"
#include "react/vehicle/tracking_controller.hpp"

namespace react::config {
namespace {

const std::filesystem::path kConfigDir = std::filesystem::path(REACT_SOURCE_DIR) / "config";

void expect_same(const planning::RobotPlannerOptions& a, const planning::RobotPlannerOptions& b) {
  EXPECT_EQ(a.robot_id, b.robot_id);
  EXPECT_EQ(a.pieces, b.pieces);
  EXPECT_DOUBLE_EQ(a.horizon_s, b.horizon_s);
  EXPECT_EQ(a.samples_per_piece, b.samples_per_piece);
  EXPECT_DOUBLE_EQ(a.weights.inter, b.weights.inter);
  EXPECT_DOUBLE_EQ(a.weights.obs, b.weights.obs);
  EXPECT_DOUBLE_EQ(a.weights.dyn, b.weights.dyn);
  EXPECT_DOUBLE_EQ(a.weights.form, b.weights.form);
  EXPECT_DOUBLE_EQ(a.weights.ctrl, b.weights.ctrl);
  EXPECT_DOUBLE_EQ(a.weights.time, b.weights.time);
  EXPECT_DOUBLE_EQ(a.d_thr_wmr, b.d_thr_wmr);
  EXPECT_DOUBLE_EQ(a.d_thr_obs, b.d_thr_obs);
  EXPECT_DOUBLE_EQ(a.inter_robot_b, b.inter_robot_b);
  EXPECT_DOUBLE_EQ(a.formation.a, b.formation.a);
  EXPECT_EQ(a.formation.kind, b.formation.kind);
  EXPECT_EQ(a.formation_neighbours, b.formation_neighbours);
  EXPECT_DOUBLE_EQ(a.max_speed, b.max_speed);
  EXPECT_DOUBLE_EQ(a.max_acceleration, b.max_acceleration);
  EXPECT_NEAR(a.max_curvature, b.max_curvature, 1e-3);  // 3.64 against tan(0.5) / 0.15
  EXPECT_EQ(a.solver.max_iterations, b.solver.max_iterations);
  EXPECT_DOUBLE_EQ(a.solver.time_cap_s, b.solver.time_cap_s);
  EXPECT_DOUBLE_EQ(a.solver.function_tolerance, b.solver.function_tolerance);
  EXPECT_DOUBLE_EQ(a.solver.gradient_tolerance, b.solver.gradient_tolerance);
  EXPECT_EQ(a.solver.lbfgs_memory, b.solver.lbfgs_memory);
  EXPECT_DOUBLE_EQ(a.safety.max_speed, b.safety.max_speed);
  EXPECT_DOUBLE_EQ(a.safety.max_acceleration, b.safety.max_acceleration);
  EXPECT_NEAR(a.safety.max_curvature, b.safety.max_curvature, 1e-3);
  EXPECT_DOUBLE_EQ(a.safety.min_robot_distance, b.safety.min_robot_distance);
  EXPECT_DOUBLE_EQ(a.safety.min_obstacle_clearance, b.safety.min_obstacle_clearance);
  EXPECT_DOUBLE_EQ(a.safety.check_step_s, b.safety.check_step_s);
  EXPECT_DOUBLE_EQ(a.safety.check_horizon_s, b.safety.check_horizon_s);
  EXPECT_DOUBLE_EQ(a.safety.severity_time_s, b.safety.severity_time_s);
  EXPECT_DOUBLE_EQ(a.continuity_tolerance, b.continuity_tolerance);
  EXPECT_DOUBLE_EQ(a.max_slow_down, b.max_slow_down);
  EXPECT_DOUBLE_EQ(a.back_out_after_s, b.back_out_after_s);
  EXPECT_DOUBLE_EQ(a.back_out_distance, b.back_out_distance);
  EXPECT_DOUBLE_EQ(a.back_out_speed, b.back_out_speed);
  EXPECT_DOUBLE_EQ(a.turn_around_distance, b.turn_around_distance);
  EXPECT_DOUBLE_EQ(a.turn_around_after_s, b.turn_around_after_s);
  EXPECT_DOUBLE_EQ(a.turn_around_speed, b.turn_around_speed);
  EXPECT_DOUBLE_EQ(a.give_way_distance, b.give_way_distance);
  EXPECT_DOUBLE_EQ(a.give_way_room, b.give_way_room);
  EXPECT_DOUBLE_EQ(a.give_way_after_s, b.give_way_after_s);
}

TEST(PlannerOptions, TheExampleFilesGiveThePlannersDefaults) {
  const PlannerConfig planner = load_planner(kConfigDir / "planner.yaml");
  const VehicleConfig vehicle = load_vehicle(kConfigDir / "vehicle.yaml");
  planning::RobotPlannerOptions expected;
  expected.robot_id = 3;
  expect_same(robot_planner_options(planner, vehicle, 3), expected);
  // And the planner accepts them.
  EXPECT_NO_THROW(planning::RobotPlanner{robot_planner_options(planner, vehicle, 3)});
}

TEST(PlannerOptions, PublicationKeysReachThePublication) {
  const planning::PlanPublicationOptions defaults =
      plan_publication_options(load_planner(kConfigDir / "planner.yaml"));
  EXPECT_DOUBLE_EQ(defaults.tolerance_m, planning::PlanPublicationOptions{}.tolerance_m);
  EXPECT_DOUBLE_EQ(defaults.window_s, planning::PlanPublicationOptions{}.window_s);
  EXPECT_DOUBLE_EQ(defaults.max_interval_s, planning::PlanPublicationOptions{}.max_interval_s);
  const planning::PlanPublicationOptions o = plan_publication_options(parse_planner(
      "publication: {tolerance_m: 0.05, window_s: 2, max_interval_s: 0.1}\n", "p.yaml"));
  EXPECT_DOUBLE_EQ(o.tolerance_m, 0.05);
  EXPECT_DOUBLE_EQ(o.window_s, 2.0);
  EXPECT_DOUBLE_EQ(o.max_interval_s, 0.1);
  EXPECT_TRUE(planning::PlanPublication::create(o).ok());
}

TEST(PlannerOptions, EveryKeyReachesThePlanner) {
  const PlannerConfig planner = parse_planner(R"(
horizon: {duration_s: 6, pieces: 12, samples_per_piece: 4}
weights: {inter: 1, obs: 2, dyn: 3, form: 4, ctrl: 5, time: 6}
collision: {d_thr_wmr: 0.5, d_thr_obs: 0.4, inter_robot_b: 0.25}
formation: {a: 2.0, laplacian: plain, neighbours: 4}
solver: {max_iterations: 30, time_cap_ms: 15, function_tolerance: 1e-7, gradient_tolerance: 1e-8,
         lbfgs_memory: 5}
safety: {check_step_s: 0.05}
recovery: {max_slow_down: 1.5, back_out_after_s: 2, back_out_distance_m: 0.3,
           back_out_speed_mps: 0.1, turn_around_distance_m: 2, turn_around_after_s: 0.5,
           turn_around_speed_mps: 0.3}
give_way: {distance_m: 0.4, room_m: 0.1, after_s: 3}
)",
                                              "p.yaml");
  const VehicleConfig vehicle = parse_vehicle(R"(
wheelbase: 0.2
limits: {max_speed: 1.5, max_acceleration: 3.0, max_steering_angle: 0.4}
)",
                                              "v.yaml");
  const planning::RobotPlannerOptions o = robot_planner_options(planner, vehicle, 7);
  EXPECT_EQ(o.robot_id, 7U);
  EXPECT_EQ(o.pieces, 12);
  EXPECT_DOUBLE_EQ(o.horizon_s, 6.0);
  EXPECT_EQ(o.samples_per_piece, 4);
  EXPECT_DOUBLE_EQ(o.weights.inter, 1.0);
  EXPECT_DOUBLE_EQ(o.weights.obs, 2.0);
  EXPECT_DOUBLE_EQ(o.weights.dyn, 3.0);
  EXPECT_DOUBLE_EQ(o.weights.form, 4.0);
  EXPECT_DOUBLE_EQ(o.weights.ctrl, 5.0);
  EXPECT_DOUBLE_EQ(o.weights.time, 6.0);
  EXPECT_DOUBLE_EQ(o.d_thr_wmr, 0.5);
  EXPECT_DOUBLE_EQ(o.d_thr_obs, 0.4);
  EXPECT_DOUBLE_EQ(o.inter_robot_b, 0.25);
  EXPECT_DOUBLE_EQ(o.formation.a, 2.0);
  EXPECT_EQ(o.formation.kind, formation::LaplacianKind::kPlain);
  EXPECT_EQ(o.formation_neighbours, 4);
  EXPECT_DOUBLE_EQ(o.max_speed, 1.5);
  EXPECT_DOUBLE_EQ(o.max_acceleration, 3.0);
  EXPECT_DOUBLE_EQ(o.max_curvature, std::tan(0.4) / 0.2);
  EXPECT_EQ(o.solver.max_iterations, 30);
  EXPECT_DOUBLE_EQ(o.solver.time_cap_s, 0.015);
  EXPECT_DOUBLE_EQ(o.solver.function_tolerance, 1e-7);
  EXPECT_DOUBLE_EQ(o.solver.gradient_tolerance, 1e-8);
  EXPECT_EQ(o.solver.lbfgs_memory, 5);
  EXPECT_DOUBLE_EQ(o.safety.min_robot_distance, 0.5);
  EXPECT_DOUBLE_EQ(o.safety.min_obstacle_clearance, 0.4);
  EXPECT_DOUBLE_EQ(o.safety.max_speed, 1.5);
  EXPECT_DOUBLE_EQ(o.safety.max_curvature, std::tan(0.4) / 0.2);
  EXPECT_DOUBLE_EQ(o.safety.check_step_s, 0.05);
  EXPECT_DOUBLE_EQ(o.max_slow_down, 1.5);
  EXPECT_DOUBLE_EQ(o.back_out_after_s, 2.0);
  EXPECT_DOUBLE_EQ(o.back_out_distance, 0.3);
  EXPECT_DOUBLE_EQ(o.back_out_speed, 0.1);
  EXPECT_DOUBLE_EQ(o.turn_around_distance, 2.0);
  EXPECT_DOUBLE_EQ(o.turn_around_after_s, 0.5);
  EXPECT_DOUBLE_EQ(o.turn_around_speed, 0.3);
  EXPECT_DOUBLE_EQ(o.give_way_distance, 0.4);
  EXPECT_DOUBLE_EQ(o.give_way_room, 0.1);
  EXPECT_DOUBLE_EQ(o.give_way_after_s, 3.0);
}

// A back-out no faster than the tracking controller reverses (config::kMaxBackOutSpeed is its
// default, kept equal here).
TEST(PlannerOptions, TheBackOutSpeedLimitIsTheControllersReverseSpeed) {
  EXPECT_DOUBLE_EQ(kMaxBackOutSpeed, vehicle::TrackingOptions{}.max_reverse_speed);
  EXPECT_LE(planning::RobotPlannerOptions{}.back_out_speed, kMaxBackOutSpeed);
}

TEST(VehicleOptions, EveryVehicleKeyReachesTheVehicleLibrary) {
  const VehicleConfig vehicle = parse_vehicle(R"(
dimensions: {length: 0.3, width: 0.2, height: 0.1}
wheelbase: 0.2
limits: {max_speed: 1.5, max_acceleration: 3.0, max_steering_angle: 0.4, max_steering_rate: 2.0}
actuators: {speed_time_constant: 0.2, steering_time_constant: 0.03}
)",
                                              "v.yaml");
  const vehicle::VehicleOptions o = vehicle_options(vehicle);
  EXPECT_DOUBLE_EQ(o.length, 0.3);
  EXPECT_DOUBLE_EQ(o.width, 0.2);
  EXPECT_DOUBLE_EQ(o.wheelbase, 0.2);
  EXPECT_DOUBLE_EQ(o.max_speed, 1.5);
  EXPECT_DOUBLE_EQ(o.max_acceleration, 3.0);
  EXPECT_DOUBLE_EQ(o.max_steering_angle, 0.4);
  EXPECT_DOUBLE_EQ(o.max_steering_rate, 2.0);
  EXPECT_DOUBLE_EQ(o.speed_time_constant, 0.2);
  EXPECT_DOUBLE_EQ(o.steering_time_constant, 0.03);
  EXPECT_DOUBLE_EQ(o.max_curvature(), vehicle.max_curvature());
  EXPECT_TRUE(vehicle::validate(o).ok());
  // The example file gives the library's defaults.
  const vehicle::VehicleOptions defaults =
      vehicle_options(load_vehicle(kConfigDir / "vehicle.yaml"));
  EXPECT_DOUBLE_EQ(defaults.wheelbase, vehicle::VehicleOptions{}.wheelbase);
  EXPECT_DOUBLE_EQ(defaults.max_steering_rate, vehicle::VehicleOptions{}.max_steering_rate);
  EXPECT_DOUBLE_EQ(defaults.steering_time_constant,
                   vehicle::VehicleOptions{}.steering_time_constant);
}

}  // namespace
}  // namespace react::config
