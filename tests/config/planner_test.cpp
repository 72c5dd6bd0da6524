#include "react/config/planner.hpp"

#include <gtest/gtest.h>

#include "test_support.hpp"

namespace react::config {
namespace {

using testing::error_text;

std::string planner_error(std::string_view yaml) {
  return error_text([&] { parse_planner(yaml, "config/planner.yaml"); });
}

TEST(Planner, DefaultsFollowThePaper) {
  const PlannerConfig planner = parse_planner("{}", "p");
  EXPECT_DOUBLE_EQ(planner.rate_hz, 20.0);
  EXPECT_DOUBLE_EQ(planner.period_s(), 0.05);
  EXPECT_DOUBLE_EQ(planner.horizon.duration_s, 4.0);
  EXPECT_EQ(planner.horizon.pieces, 8);
  EXPECT_EQ(planner.horizon.samples_per_piece, 8);
  EXPECT_DOUBLE_EQ(planner.weights.inter, 10000.0);
  EXPECT_DOUBLE_EQ(planner.weights.obs, 10000.0);
  EXPECT_DOUBLE_EQ(planner.weights.dyn, 1000.0);
  EXPECT_DOUBLE_EQ(planner.weights.form, 100.0);
  EXPECT_DOUBLE_EQ(planner.weights.ctrl, 1.0);
  EXPECT_DOUBLE_EQ(planner.weights.time, 10.0);
  EXPECT_DOUBLE_EQ(planner.collision.d_thr_wmr, 0.35);
  EXPECT_DOUBLE_EQ(planner.collision.d_thr_obs, 0.30);
  EXPECT_DOUBLE_EQ(planner.collision.inter_robot_b, 0.7);
  EXPECT_DOUBLE_EQ(planner.formation.a, 1.0);
  EXPECT_EQ(planner.formation.laplacian, LaplacianKind::kNormalized);
  EXPECT_EQ(planner.formation.neighbours, 8);
  EXPECT_EQ(planner.solver.max_iterations, 20);
  EXPECT_DOUBLE_EQ(planner.solver.time_cap_ms, 20.0);
  EXPECT_DOUBLE_EQ(planner.solver.function_tolerance, 1e-10);
  EXPECT_DOUBLE_EQ(planner.solver.gradient_tolerance, 1e-6);
  EXPECT_EQ(planner.solver.lbfgs_memory, 8);
  EXPECT_DOUBLE_EQ(planner.safety.check_step_s, 0.02);
  EXPECT_DOUBLE_EQ(planner.safety.check_horizon_s, 1.5);
  EXPECT_DOUBLE_EQ(planner.safety.severity_time_s, 0.5);
  EXPECT_DOUBLE_EQ(planner.continuity_tolerance_mps, 0.3);
  EXPECT_DOUBLE_EQ(planner.recovery.max_slow_down, 1.25);
  EXPECT_DOUBLE_EQ(planner.recovery.back_out_after_s, 1.0);
  EXPECT_DOUBLE_EQ(planner.recovery.back_out_distance_m, 0.2);
  EXPECT_DOUBLE_EQ(planner.recovery.back_out_speed_mps, 0.2);
  EXPECT_DOUBLE_EQ(planner.recovery.turn_around_distance_m, 1.0);
  EXPECT_DOUBLE_EQ(planner.recovery.turn_around_after_s, 1.0);
  EXPECT_DOUBLE_EQ(planner.recovery.turn_around_speed_mps, 0.5);
  EXPECT_DOUBLE_EQ(planner.give_way.distance_m, 0.3);
  EXPECT_DOUBLE_EQ(planner.give_way.room_m, 0.25);
  EXPECT_DOUBLE_EQ(planner.give_way.after_s, 2.0);
  // The collision terms an order of magnitude above the others (paper Sec. IV-D).
  EXPECT_GE(planner.weights.inter, 10.0 * planner.weights.dyn);
  EXPECT_GE(planner.weights.obs, 10.0 * planner.weights.dyn);
}

TEST(Planner, ReadsEveryKey) {
  const PlannerConfig planner = parse_planner(R"(
rate_hz: 10
continuity_tolerance_mps: 0
horizon: {duration_s: 6, pieces: 12, samples_per_piece: 4}
weights: {inter: 1, obs: 2, dyn: 3, form: 4, ctrl: 5, time: 0}
collision: {d_thr_wmr: 0.5, d_thr_obs: 0.4, inter_robot_b: 0.25}
formation: {a: 2.5, laplacian: plain, neighbours: 0}
solver: {max_iterations: 30, time_cap_ms: 99.5, function_tolerance: 0, gradient_tolerance: 1e-8,
         lbfgs_memory: 3}
safety: {check_step_s: 0.1, check_horizon_s: 0, severity_time_s: 2}
publication: {tolerance_m: 0, window_s: 3, max_interval_s: 0.1}
)",
                                              "p");
  EXPECT_DOUBLE_EQ(planner.rate_hz, 10.0);
  EXPECT_DOUBLE_EQ(planner.horizon.duration_s, 6.0);
  EXPECT_EQ(planner.horizon.pieces, 12);
  EXPECT_EQ(planner.horizon.samples_per_piece, 4);
  EXPECT_DOUBLE_EQ(planner.weights.inter, 1.0);
  EXPECT_DOUBLE_EQ(planner.weights.obs, 2.0);
  EXPECT_DOUBLE_EQ(planner.weights.dyn, 3.0);
  EXPECT_DOUBLE_EQ(planner.weights.form, 4.0);
  EXPECT_DOUBLE_EQ(planner.weights.ctrl, 5.0);
  EXPECT_DOUBLE_EQ(planner.weights.time, 0.0);
  EXPECT_DOUBLE_EQ(planner.collision.d_thr_wmr, 0.5);
  EXPECT_DOUBLE_EQ(planner.collision.d_thr_obs, 0.4);
  EXPECT_DOUBLE_EQ(planner.collision.inter_robot_b, 0.25);
  EXPECT_DOUBLE_EQ(planner.formation.a, 2.5);
  EXPECT_EQ(planner.formation.laplacian, LaplacianKind::kPlain);
  EXPECT_EQ(planner.formation.neighbours, 0);
  EXPECT_EQ(planner.solver.max_iterations, 30);
  EXPECT_DOUBLE_EQ(planner.solver.time_cap_ms, 99.5);
  EXPECT_DOUBLE_EQ(planner.solver.function_tolerance, 0.0);
  EXPECT_DOUBLE_EQ(planner.solver.gradient_tolerance, 1e-8);
  EXPECT_EQ(planner.solver.lbfgs_memory, 3);
  EXPECT_DOUBLE_EQ(planner.safety.check_step_s, 0.1);
  EXPECT_DOUBLE_EQ(planner.safety.check_horizon_s, 0.0);
  EXPECT_DOUBLE_EQ(planner.safety.severity_time_s, 2.0);
  EXPECT_DOUBLE_EQ(planner.continuity_tolerance_mps, 0.0);
  EXPECT_DOUBLE_EQ(planner.publication.tolerance_m, 0.0);
  EXPECT_DOUBLE_EQ(planner.publication.window_s, 3.0);
  EXPECT_DOUBLE_EQ(planner.publication.max_interval_s, 0.1);
}

TEST(Planner, PublicationWithinTheTrajectoryDeadline) {
  EXPECT_EQ(planner_error("publication:\n  max_interval_s: 0.2\n"),
            "config/planner.yaml: publication.max_interval_s: must be in (0, 0.2), got 0.2 "
            "(line 2, column 19)");
  EXPECT_EQ(planner_error("publication: {tolerance_m: -0.01}\n"),
            "config/planner.yaml: publication.tolerance_m: must be >= 0, got -0.01 "
            "(line 1, column 28)");
  EXPECT_EQ(planner_error("publication: {window_s: 0}\n"),
            "config/planner.yaml: publication.window_s: must be > 0, got 0 (line 1, column 25)");
}

TEST(Planner, LaplacianNames) {
  EXPECT_EQ(to_string(LaplacianKind::kNormalized), "normalized");
  EXPECT_EQ(to_string(LaplacianKind::kPlain), "plain");
  EXPECT_EQ(planner_error("formation: {laplacian: normalised}\n"),
            "config/planner.yaml: formation.laplacian: expected normalized or plain, got "
            "'normalised' (line 1, column 24)");
}

TEST(Planner, InterRobotBStrictlyBetweenZeroAndOne) {
  EXPECT_EQ(planner_error("collision:\n  inter_robot_b: 1.5\n"),
            "config/planner.yaml: collision.inter_robot_b: must be in (0, 1), got 1.5 "
            "(line 2, column 18)");
  EXPECT_EQ(planner_error("collision:\n  inter_robot_b: 1\n"),
            "config/planner.yaml: collision.inter_robot_b: must be in (0, 1), got 1 "
            "(line 2, column 18)");
  EXPECT_EQ(planner_error("collision:\n  inter_robot_b: 0\n"),
            "config/planner.yaml: collision.inter_robot_b: must be in (0, 1), got 0 "
            "(line 2, column 18)");
}

TEST(Planner, WeightsNonNegative) {
  EXPECT_EQ(planner_error("weights:\n  inter: -1\n"),
            "config/planner.yaml: weights.inter: must be >= 0, got -1 (line 2, column 10)");
  EXPECT_EQ(planner_error("weights:\n  inter: high\n"),
            "config/planner.yaml: weights.inter: expected number, got 'high' (line 2, column 10)");
  EXPECT_EQ(planner_error("weights:\n  inter: [1, 2]\n"),
            "config/planner.yaml: weights.inter: expected number, got sequence "
            "(line 2, column 10)");
  EXPECT_EQ(planner_error("weights:\n  lambda_inter: 1\n"),
            "config/planner.yaml: weights.lambda_inter: unknown key (expected one of: inter, obs, "
            "dyn, form, ctrl, time) (line 2, column 3)");
}

TEST(Planner, ThresholdsPositive) {
  EXPECT_EQ(planner_error("collision: {d_thr_wmr: 0}\n"),
            "config/planner.yaml: collision.d_thr_wmr: must be > 0, got 0 (line 1, column 24)");
  EXPECT_EQ(planner_error("collision: {d_thr_obs: -0.3}\n"),
            "config/planner.yaml: collision.d_thr_obs: must be > 0, got -0.3 (line 1, column 24)");
  EXPECT_EQ(planner_error("formation: {a: 0}\n"),
            "config/planner.yaml: formation.a: must be > 0, got 0 (line 1, column 16)");
  EXPECT_EQ(planner_error("formation: {neighbours: -1}\n"),
            "config/planner.yaml: formation.neighbours: must be >= 0, got -1 (line 1, column 25)");
  EXPECT_EQ(planner_error("rate_hz: 0\n"),
            "config/planner.yaml: rate_hz: must be > 0, got 0 (line 1, column 10)");
}

TEST(Planner, Horizon) {
  EXPECT_EQ(planner_error("horizon: {pieces: 65}\n"),
            "config/planner.yaml: horizon.pieces: must be in [2, 64], got 65 (line 1, column 19)");
  EXPECT_EQ(planner_error("horizon: {pieces: 0}\n"),
            "config/planner.yaml: horizon.pieces: must be in [2, 64], got 0 (line 1, column 19)");
  EXPECT_EQ(planner_error("horizon: {pieces: 8.5}\n"),
            "config/planner.yaml: horizon.pieces: expected integer, got '8.5' "
            "(line 1, column 19)");
  EXPECT_EQ(planner_error("horizon: {samples_per_piece: 0}\n"),
            "config/planner.yaml: horizon.samples_per_piece: must be >= 1, got 0 "
            "(line 1, column 30)");
  EXPECT_EQ(planner_error("horizon: {duration_s: 0}\n"),
            "config/planner.yaml: horizon.duration_s: must be > 0, got 0 (line 1, column 23)");
}

TEST(Planner, TimeCapBelowThePlanningPeriod) {
  EXPECT_EQ(planner_error("rate_hz: 50\nsolver: {time_cap_ms: 20}\n"),
            "config/planner.yaml: solver.time_cap_ms: must be < 1000 / rate_hz = 20 ms, got 20 "
            "(line 2, column 23)");
  // The default cap (20 ms) against a faster rate, without the key written.
  EXPECT_EQ(planner_error("rate_hz: 100\n"),
            "config/planner.yaml: solver.time_cap_ms: must be < 1000 / rate_hz = 10 ms, got 20 "
            "(line 1, column 1)");
  EXPECT_EQ(planner_error("solver: {time_cap_ms: 0}\n"),
            "config/planner.yaml: solver.time_cap_ms: must be > 0, got 0 (line 1, column 23)");
}

TEST(Planner, Solver) {
  EXPECT_EQ(planner_error("solver: {max_iterations: 0}\n"),
            "config/planner.yaml: solver.max_iterations: must be >= 1, got 0 "
            "(line 1, column 26)");
  EXPECT_EQ(planner_error("solver: {lbfgs_memory: 0}\n"),
            "config/planner.yaml: solver.lbfgs_memory: must be >= 1, got 0 (line 1, column 24)");
  EXPECT_EQ(planner_error("solver: {gradient_tolerance: -1e-6}\n"),
            "config/planner.yaml: solver.gradient_tolerance: must be >= 0, got -1e-06 "
            "(line 1, column 30)");
}

TEST(Planner, SafetyCheckStep) {
  EXPECT_EQ(planner_error("safety: {check_step_s: 0}\n"),
            "config/planner.yaml: safety.check_step_s: must be > 0, got 0 (line 1, column 24)");
  EXPECT_EQ(planner_error("safety: {check_step_s: 5}\n"),
            "config/planner.yaml: safety.check_step_s: must be <= horizon.duration_s (4), got 5 "
            "(line 1, column 24)");
  EXPECT_EQ(
      planner_error("safety: {check_horizon_s: -1}\n"),
      "config/planner.yaml: safety.check_horizon_s: must be >= 0, got -1 (line 1, column 27)");
  EXPECT_EQ(planner_error("safety: {check_horizon_s: 0.01}\n"),
            "config/planner.yaml: safety.check_horizon_s: must be 0 or >= check_step_s (0.02), got "
            "0.01 (line 1, column 27)");
  EXPECT_EQ(planner_error("safety: {severity_time_s: 0}\n"),
            "config/planner.yaml: safety.severity_time_s: must be > 0, got 0 (line 1, column 27)");
  EXPECT_EQ(planner_error("continuity_tolerance_mps: -0.1\n"),
            "config/planner.yaml: continuity_tolerance_mps: must be >= 0, got -0.1 (line 1, "
            "column 27)");
}

TEST(Planner, Recovery) {
  EXPECT_EQ(planner_error("recovery: {max_slow_down: 0.9}\n"),
            "config/planner.yaml: recovery.max_slow_down: must be >= 1, got 0.9 (line 1, column "
            "27)");
  EXPECT_EQ(planner_error("recovery: {back_out_after_s: -1}\n"),
            "config/planner.yaml: recovery.back_out_after_s: must be >= 0, got -1 (line 1, column "
            "30)");
  EXPECT_EQ(planner_error("recovery: {back_out_distance_m: 0}\n"),
            "config/planner.yaml: recovery.back_out_distance_m: must be > 0, got 0 (line 1, "
            "column 33)");
  EXPECT_EQ(planner_error("recovery: {back_out_speed_mps: 0.5}\n"),
            "config/planner.yaml: recovery.back_out_speed_mps: must be <= the tracking "
            "controller's reverse speed 0.3 m/s, got 0.5 (line 1, column 32)");
  EXPECT_EQ(planner_error("recovery: {turn_around_distance_m: -1}\n"),
            "config/planner.yaml: recovery.turn_around_distance_m: must be >= 0, got -1 (line 1, "
            "column 36)");
  EXPECT_EQ(planner_error("recovery: {turn_around_after_s: 0}\n"),
            "config/planner.yaml: recovery.turn_around_after_s: must be > 0, got 0 (line 1, "
            "column 33)");
  EXPECT_EQ(planner_error("recovery: {turn_around_speed_mps: 0}\n"),
            "config/planner.yaml: recovery.turn_around_speed_mps: must be > 0, got 0 (line 1, "
            "column 35)");
  EXPECT_EQ(planner_error("recovery: {back_up: 1}\n").substr(0, 40),
            "config/planner.yaml: recovery.back_up: u");
}

TEST(Planner, GiveWay) {
  const PlannerConfig planner =
      parse_planner("give_way: {distance_m: 0.4, room_m: 0, after_s: 3}\n", "p.yaml");
  EXPECT_DOUBLE_EQ(planner.give_way.distance_m, 0.4);
  EXPECT_DOUBLE_EQ(planner.give_way.room_m, 0.0);
  EXPECT_DOUBLE_EQ(planner.give_way.after_s, 3.0);
  EXPECT_EQ(planner_error("give_way: {distance_m: 0}\n"),
            "config/planner.yaml: give_way.distance_m: must be > 0, got 0 (line 1, column 24)");
  EXPECT_EQ(planner_error("give_way: {room_m: -0.1}\n"),
            "config/planner.yaml: give_way.room_m: must be >= 0, got -0.1 (line 1, column 20)");
  EXPECT_EQ(planner_error("give_way: {after_s: -1}\n"),
            "config/planner.yaml: give_way.after_s: must be >= 0, got -1 (line 1, column 21)");
}

}  // namespace
}  // namespace react::config
