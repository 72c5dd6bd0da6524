// RobotPlanner: the 20 Hz planning step (JSTP + safety fallback) over consecutive cycles.

#include "react/planning/planner.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace react::planning {
namespace {

constexpr TimeNs kCycle = 50'000'000;  // 20 Hz
constexpr double kSpeed = 0.5;

RobotPlannerOptions test_options() {
  RobotPlannerOptions options;
  options.solver.time_cap_s = 1.0;  // iterations end the solve, not a loaded test machine's clock
  return options;
}

// The goal on the straight road along +x: the point reached at kSpeed at now + horizon.
PlannerInput road_input(TimeNs now, const Eigen::Vector2d& p, const Eigen::Vector2d& v,
                        const Eigen::Vector2d& a, double horizon) {
  PlannerInput input;
  input.now = now;
  input.position = p;
  input.velocity = v;
  input.acceleration = a;
  input.goal_position = Eigen::Vector2d(kSpeed * (to_seconds(now) + horizon), 0.0);
  input.goal_velocity = Eigen::Vector2d(kSpeed, 0.0);
  return input;
}

double min_clearance(const PlannedTrajectory& t, TimeNs from, TimeNs to,
                     const std::vector<Eigen::Vector2d>& points) {
  double best = 1e9;
  for (TimeNs s = from; s <= to; s += 5'000'000) {
    for (const Eigen::Vector2d& q : points) best = std::min(best, (t.position_at(s) - q).norm());
  }
  return best;
}

TEST(RobotPlanner, RejectsBadOptionsAndInput) {
  RobotPlannerOptions bad;
  bad.pieces = 1;
  EXPECT_THROW(RobotPlanner{bad}, std::invalid_argument);
  bad = RobotPlannerOptions{};
  bad.guide_cell = -0.1;
  EXPECT_THROW(RobotPlanner{bad}, std::invalid_argument);
  RobotPlanner planner(test_options());
  PlannerInput input = road_input(0, {0.0, 0.0}, {kSpeed, 0.0}, {0.0, 0.0}, 4.0);
  input.position.x() = std::nan("");
  EXPECT_FALSE(planner.plan(input).ok());
  input = road_input(0, {0.0, 0.0}, {kSpeed, 0.0}, {0.0, 0.0}, 4.0);
  const Eigen::Matrix2Xd offsets = Eigen::Matrix2Xd::Zero(2, 3);
  input.formation_offsets = &offsets;
  input.formation_index = 3;
  EXPECT_FALSE(planner.plan(input).ok());
  EXPECT_FALSE(planner.previous().has_value());
}

TEST(RobotPlanner, StraightRoadWarmStartsAndStaysOptimized) {
  RobotPlanner planner(test_options());
  Eigen::Vector2d p(0.0, 0.0), v(kSpeed, 0.0), a(0.0, 0.0);
  for (int cycle = 0; cycle < 40; ++cycle) {
    const TimeNs now = cycle * kCycle;
    const Result<PlannerOutput> out =
        planner.plan(road_input(now, p, v, a, planner.options().horizon_s));
    ASSERT_TRUE(out.ok()) << out.error().message;
    ASSERT_TRUE(out->solver_ok) << out->solver_error;
    EXPECT_EQ(out->plan.outcome, PlanOutcome::kOptimized)
        << "cycle " << cycle << ": " << to_string(out->plan.candidate_report.violation);
    // After the first cycle the warm start competes with the straight line (the cheaper one
    // is used); on a straight road they are nearly the same.
    if (cycle == 0) {
      EXPECT_EQ(out->initial_guess, InitialGuess::kStraightLine);
    } else {
      EXPECT_NE(out->initial_guess, InitialGuess::kSeedPath);
    }
    EXPECT_EQ(out->plan.trajectory.start_time, now);
    EXPECT_NEAR(out->terms.total(), out->solver.cost, 1e-6 * std::max(1.0, out->solver.cost));
    EXPECT_EQ(out->terms.obs, 0.0);
    ASSERT_TRUE(planner.previous().has_value());
    const PlannedTrajectory& t = *planner.previous();
    p = t.position_at(now + kCycle);
    v = t.velocity_at(now + kCycle);
    a = t.acceleration_at(now + kCycle);
    EXPECT_NEAR(p.y(), 0.0, 1e-3);
  }
  EXPECT_GT(p.x(), 0.8 * kSpeed * 2.0);  // 40 cycles = 2 s
}

TEST(RobotPlanner, ABrakingPreviousTrajectoryGivesWayToTheStraightLine) {
  // The previous plan braked to a stop within 0.15 s; shifted to now it holds its stop point for
  // the rest of the horizon, a stop-and-go guess far costlier than the straight line.
  RobotPlanner planner(test_options());
  const Eigen::Vector2d p(0.0, 0.0), v(kSpeed, 0.0), a(0.0, 0.0);
  planner.set_previous(braking_trajectory(p, v, a, 0, 2.0));
  const Result<PlannerOutput> out =
      planner.plan(road_input(kCycle / 5, p, v, a, planner.options().horizon_s));
  ASSERT_TRUE(out.ok()) << out.error().message;
  EXPECT_EQ(out->initial_guess, InitialGuess::kStraightLine);
  EXPECT_EQ(out->plan.outcome, PlanOutcome::kOptimized);
}

TEST(RobotPlanner, PassesAnObstacleAheadWithClearance) {
  RobotPlanner planner(test_options());
  std::vector<Eigen::Vector2d> points;  // a disc of radius 0.1 m at (2.0, 0.05)
  for (int k = 0; k < 12; ++k) {
    const double angle = 2.0 * M_PI * k / 12.0;
    points.emplace_back(2.0 + 0.1 * std::cos(angle), 0.05 + 0.1 * std::sin(angle));
  }
  const double d_thr_obs = planner.options().d_thr_obs;
  Eigen::Vector2d p(0.0, 0.0), v(kSpeed, 0.0), a(0.0, 0.0);
  double clearance = 1e9;
  int fallbacks = 0;
  for (int cycle = 0; cycle < 160; ++cycle) {  // 8 s at 0.5 m/s: well past the obstacle
    const TimeNs now = cycle * kCycle;
    PlannerInput input = road_input(now, p, v, a, planner.options().horizon_s);
    input.static_points = &points;
    const Result<PlannerOutput> out = planner.plan(input);
    ASSERT_TRUE(out.ok()) << out.error().message;
    if (out->plan.outcome != PlanOutcome::kOptimized) ++fallbacks;
    const PlannedTrajectory& t = out->plan.trajectory;
    clearance = std::min(clearance, min_clearance(t, now, now + kCycle, points));
    p = t.position_at(now + kCycle);
    v = t.velocity_at(now + kCycle);
    a = t.acceleration_at(now + kCycle);
  }
  EXPECT_GE(clearance, d_thr_obs) << "clearance " << clearance;
  EXPECT_GT(p.x(), 3.0) << "the robot did not get past the obstacle";
  // The soft P_dyn is not always met within the iteration cap around the obstacle, so the
  // explicit check rejects some candidates (kept previous); the robot must still keep moving.
  EXPECT_LT(fallbacks, 100) << fallbacks << " of 160 cycles fell back";
  RecordProperty("fallbacks", fallbacks);
}

// A wall across the straight line to the goal (DESIGN.md: an optimiser stuck beside a wall stops
// the robot): the guide path round its end seeds the solve, and the robot, from rest, gets round
// the wall to the goal without touching it. Without the guide it stays behind the wall.
TEST(RobotPlanner, AWallAcrossTheWayIsPassedAlongTheGuidePath) {
  std::vector<Eigen::Vector2d> wall;  // x = 1.5, y from -0.5 to 1.5, a point every 5 cm
  for (int k = 0; k <= 40; ++k) wall.emplace_back(1.5, -0.5 + 0.05 * k);
  const auto run = [&](double guide_cell, bool& guided) {
    RobotPlannerOptions options = test_options();
    options.guide_cell = guide_cell;
    RobotPlanner planner(options);
    Eigen::Vector2d p(0.0, 0.0), v(0.0, 0.0), a(0.0, 0.0);
    double clearance = 1e9;
    guided = false;
    for (int cycle = 0; cycle < 200; ++cycle) {  // 10 s
      const TimeNs now = cycle * kCycle;
      PlannerInput input;
      input.now = now;
      input.position = p;
      input.velocity = v;
      input.acceleration = a;
      input.goal_position = Eigen::Vector2d(3.0, 0.0);
      input.static_points = &wall;
      const Result<PlannerOutput> out = planner.plan(input);
      EXPECT_TRUE(out.ok());
      if (!out.ok()) break;
      guided = guided || out->initial_guess == InitialGuess::kGuidePath;
      const PlannedTrajectory& t = out->plan.trajectory;
      clearance = std::min(clearance, min_clearance(t, now, now + kCycle, wall));
      p = t.position_at(now + kCycle);
      v = t.velocity_at(now + kCycle);
      a = t.acceleration_at(now + kCycle);
    }
    EXPECT_GE(clearance, options.d_thr_obs) << "guide_cell " << guide_cell;
    return p;
  };
  bool guided = false;
  const Eigen::Vector2d with_guide = run(0.1, guided);
  EXPECT_TRUE(guided);
  EXPECT_LT((with_guide - Eigen::Vector2d(3.0, 0.0)).norm(), 0.3) << with_guide.transpose();
  const Eigen::Vector2d without = run(0.0, guided);
  EXPECT_FALSE(guided);
  EXPECT_LT(without.x(), 1.5) << without.transpose();
}

TEST(RobotPlanner, ObstacleOnThePathNeverGivesAnUnsafeTrajectory) {
  for (const double ahead : {0.2, 0.45, 0.7}) {
    RobotPlanner planner(test_options());
    const Eigen::Vector2d p(0.0, 0.0), v(kSpeed, 0.0), a(0.0, 0.0);
    ASSERT_TRUE(planner.plan(road_input(0, p, v, a, 4.0)).ok());
    // One cycle later an obstacle appears right on the planned path.
    const TimeNs now = kCycle;
    const PlannedTrajectory previous = *planner.previous();
    const Eigen::Vector2d here = previous.position_at(now);
    const std::vector<Eigen::Vector2d> points = {here + Eigen::Vector2d(ahead, 0.0)};
    PlannerInput input =
        road_input(now, here, previous.velocity_at(now), previous.acceleration_at(now), 4.0);
    input.static_points = &points;
    SafetyEnvironment environment;
    environment.static_points = &points;
    ASSERT_FALSE(check_trajectory(previous, now, environment, planner.options().safety).ok());
    const Result<PlannerOutput> out = planner.plan(input);
    ASSERT_TRUE(out.ok()) << out.error().message;
    if (ahead < planner.options().d_thr_obs) {
      // Inside d_thr_obs already: nothing from here on is safe, and the previous plan is not.
      EXPECT_EQ(out->plan.outcome, PlanOutcome::kBraking) << "ahead " << ahead;
    }
    if (out->plan.outcome != PlanOutcome::kBraking) {
      EXPECT_TRUE(
          check_trajectory(out->plan.trajectory, now, environment, planner.options().safety).ok())
          << "ahead " << ahead;
    }
    EXPECT_NE(out->plan.outcome, PlanOutcome::kKeptPrevious);  // the previous one is unsafe
  }
}

}  // namespace
}  // namespace react::planning
