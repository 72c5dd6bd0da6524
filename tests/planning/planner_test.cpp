// RobotPlanner: the 20 Hz planning step (JSTP + safety fallback) over consecutive cycles.

#include "react/planning/planner.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <tuple>
#include <utility>
#include <vector>

#include "react/planning/terms.hpp"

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
  // A room per other robot, each finite and >= 0.
  input = road_input(0, {0.0, 0.0}, {kSpeed, 0.0}, {0.0, 0.0}, 4.0);
  const std::vector<PlannedTrajectory> others{
      rest_to_rest_trajectory({2.0, 1.0}, {2.0, 1.0}, 4.0, 0)};
  input.others = &others;
  const std::vector<double> two_rooms{0.1, 0.1};
  input.others_room = two_rooms;
  EXPECT_EQ(planner.plan(input).error().message, "RobotPlanner: 2 rooms for 1 other robots");
  const std::vector<double> negative{-0.1};
  input.others_room = negative;
  EXPECT_FALSE(planner.plan(input).ok());
  EXPECT_FALSE(planner.previous().has_value());
}

// P_dyn's curvature penalty for a sample at speed v whose true curvature is `factor` times the
// check's limit, with the planner's P_dyn options (threshold (1 - dynamics_margin) x limit).
double curvature_penalty(const RobotPlannerOptions& o, double v, double factor) {
  DynamicsTermOptions dyn;
  dyn.weight = 1.0;
  dyn.max_curvature = (1.0 - o.dynamics_margin) * o.max_curvature;
  dyn.curvature_speed_epsilon = o.curvature_speed_epsilon;
  DynamicsTerm term(dyn);
  SampleState state;
  state.v = Eigen::Vector2d(v, 0.0);
  state.a = Eigen::Vector2d(0.0, factor * o.safety.max_curvature * v * v);  // kappa = a_y / v^2
  SampleGradient gradient;
  return term.evaluate(state, gradient);
}

TEST(RobotPlanner, TheCurvaturePenaltyStartsBeforeTheCheckRejects) {
  const RobotPlannerOptions defaults;
  ASSERT_TRUE(penalty_covers_curvature_check(defaults));
  EXPECT_NO_THROW(RobotPlanner{defaults});
  // Up to 0.6 m/s, where the speed and acceleration (kappa v^2) stay below their penalties.
  for (double v = defaults.safety.curvature_min_speed; v <= 0.6; v += 0.01) {
    EXPECT_GT(curvature_penalty(defaults, v, 1.0 + 1e-6), 0.0) << "at " << v << " m/s";
  }
  // The earlier eps = 0.02 underestimated the curvature at 0.05 m/s by 20 %: 5 % over the limit
  // went unpenalised there, and the check refused it.
  RobotPlannerOptions old = defaults;
  old.curvature_speed_epsilon = 0.02;
  EXPECT_EQ(curvature_penalty(old, 0.05, 1.05), 0.0);
  EXPECT_FALSE(penalty_covers_curvature_check(old));
  EXPECT_THROW(RobotPlanner{old}, std::invalid_argument);
  // A larger margin makes room for it again; a check at every speed needs eps = 0.
  old.dynamics_margin = 0.25;
  EXPECT_TRUE(penalty_covers_curvature_check(old));
  EXPECT_GT(curvature_penalty(old, 0.05, 1.0 + 1e-6), 0.0);
  RobotPlannerOptions every_speed = defaults;
  every_speed.safety.curvature_min_speed = 0.0;
  EXPECT_FALSE(penalty_covers_curvature_check(every_speed));
  every_speed.curvature_speed_epsilon = 0.0;
  EXPECT_TRUE(penalty_covers_curvature_check(every_speed));
}

TEST(FormationNeighbourhood, TheNearestSlotsWithTiesByIndex) {
  // A 3 x 4 grid, 1 m apart: columns u = 3 * row + lane.
  Eigen::Matrix2Xd offsets(2, 12);
  for (int u = 0; u < 12; ++u) offsets.col(u) = Eigen::Vector2d(-(u / 3), (u % 3) - 1.0);
  EXPECT_EQ(formation_neighbourhood(offsets, 4, 4), (std::vector<int>{1, 3, 4, 5, 7}));
  // From the corner 0: 1 and 3 at 1 m, then 4 at 1.41 m, then 2 and 6 at 2 m (2 by index).
  EXPECT_EQ(formation_neighbourhood(offsets, 0, 4), (std::vector<int>{0, 1, 2, 3, 4}));
  const std::vector<int> all = {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11};
  EXPECT_EQ(formation_neighbourhood(offsets, 7, 0), all);
  EXPECT_EQ(formation_neighbourhood(offsets, 7, 11), all);
  EXPECT_EQ(formation_neighbourhood(offsets, 7, 30), all);
  EXPECT_EQ(formation_neighbourhood(offsets, 11, 10).size(), 11U);
  RobotPlannerOptions bad;
  bad.formation_neighbours = -1;
  EXPECT_THROW(RobotPlanner{bad}, std::invalid_argument);
}

TEST(RobotPlanner, FormationNeighboursPlanAsTheirSubFormation) {
  // 15 robots in three lanes; robot 7 with neighbours = 8 plans exactly as it does in the
  // formation of its 9-robot neighbourhood with the complete graph.
  const TimeNs now = 3 * kCycle;
  Eigen::Matrix2Xd offsets(2, 15);
  for (int u = 0; u < 15; ++u) offsets.col(u) = Eigen::Vector2d(-0.6 * (u / 3), 0.6 * (u % 3 - 1));
  const Eigen::Vector2d centre(1.0, 0.0);
  std::vector<PlannedTrajectory> trajectories(15);
  for (int u = 0; u < 15; ++u) {
    PlannedTrajectory& t = trajectories[static_cast<std::size_t>(u)];
    t.robot_id = static_cast<RobotId>(u + 1);
    t.start_time = now - kCycle;
    QuinticPiece piece;
    piece.duration = 4.0;
    piece.coefficients.setZero();
    // Slightly off their slots (so that P_form is active), moving at kSpeed.
    piece.coefficients.col(0) =
        centre + offsets.col(u) + Eigen::Vector2d(0.02 * (u % 4), -0.01 * (u % 3));
    piece.coefficients(0, 1) = kSpeed;
    t.pieces = {piece};
  }
  const int ego = 7;
  const auto input_for = [&](const Eigen::Matrix2Xd& formation, int index,
                             const std::vector<const PlannedTrajectory*>& by_column) {
    PlannerInput input = road_input(now, centre + offsets.col(ego), {kSpeed, 0.0}, {0.0, 0.0}, 4.0);
    input.goal_position = centre + offsets.col(ego) + Eigen::Vector2d(kSpeed * 4.0, 0.0);
    input.formation_offsets = &formation;
    input.formation_index = index;
    input.formation_trajectories = by_column;
    return input;
  };
  std::vector<const PlannedTrajectory*> all(15);
  for (int u = 0; u < 15; ++u)
    all[static_cast<std::size_t>(u)] =
        u == ego ? nullptr : &trajectories[static_cast<std::size_t>(u)];
  RobotPlannerOptions options = test_options();
  options.formation_neighbours = 8;
  RobotPlanner limited(options);
  const Result<PlannerOutput> a = limited.plan(input_for(offsets, ego, all));

  const std::vector<int> columns = formation_neighbourhood(offsets, ego, 8);
  ASSERT_EQ(columns.size(), 9U);
  Eigen::Matrix2Xd sub(2, 9);
  std::vector<const PlannedTrajectory*> sub_trajectories(9);
  int sub_ego = -1;
  for (int k = 0; k < 9; ++k) {
    const int u = columns[static_cast<std::size_t>(k)];
    sub.col(k) = offsets.col(u);
    sub_trajectories[static_cast<std::size_t>(k)] = all[static_cast<std::size_t>(u)];
    if (u == ego) sub_ego = k;
  }
  options.formation_neighbours = 0;
  RobotPlanner complete(options);
  const Result<PlannerOutput> b = complete.plan(input_for(sub, sub_ego, sub_trajectories));
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_GT(a->terms.form, 0.0);
  EXPECT_EQ(a->terms.form, b->terms.form);
  EXPECT_EQ(a->solver.iterations, b->solver.iterations);
  ASSERT_EQ(a->candidate.pieces.size(), b->candidate.pieces.size());
  for (std::size_t i = 0; i < a->candidate.pieces.size(); ++i) {
    EXPECT_EQ(a->candidate.pieces[i].coefficients, b->candidate.pieces[i].coefficients) << i;
  }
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

// A robot right behind an obstacle driving its way at a third of its speed (scenario
// dynamic_obstacle): the straight line and the warm start run through the obstacle, and P_obs
// pushes them back, not aside. The guide path round the obstacle's sweep over the horizon seeds
// a way past it, and the robot overtakes with its clearance kept.
TEST(RobotPlanner, ARobotRightBehindASlowObstacleOvertakesRoundItsSweep) {
  const std::vector<TrackedObstacle> obstacles = {
      TrackedObstacle{1, {0.8, 0.0}, {0.15, 0.0}, 0.15}};
  const auto centre = [&](TimeNs t) {
    return Eigen::Vector2d(obstacles[0].position + obstacles[0].velocity * to_seconds(t));
  };
  RobotPlanner planner(test_options());
  Eigen::Vector2d p(0.0, 0.0), v(0.15, 0.0), a(0.0, 0.0);
  double clearance = 1e9;
  bool guided = false;
  for (int cycle = 0; cycle < 200; ++cycle) {  // 10 s
    const TimeNs now = cycle * kCycle;
    PlannerInput input = road_input(now, p, v, a, planner.options().horizon_s);
    input.obstacles = &obstacles;
    input.obstacles_stamp = 0;
    const Result<PlannerOutput> out = planner.plan(input);
    ASSERT_TRUE(out.ok()) << out.error().message;
    guided = guided || out->initial_guess == InitialGuess::kGuidePath;
    const PlannedTrajectory& t = out->plan.trajectory;
    for (TimeNs s = now; s <= now + kCycle; s += 5'000'000) {
      clearance = std::min(clearance, (t.position_at(s) - centre(s)).norm() - 0.15);
    }
    p = t.position_at(now + kCycle);
    v = t.velocity_at(now + kCycle);
    a = t.acceleration_at(now + kCycle);
  }
  EXPECT_TRUE(guided);
  EXPECT_GT(p.x(), centre(200 * kCycle).x() + 1.0) << "still behind the obstacle at " << p.x();
  EXPECT_GE(clearance, planner.options().d_thr_obs) << "clearance " << clearance;
}

// The start state (RobotPlannerOptions::continuity_tolerance): replanning a robot at rest, whose
// measured acceleration is 0, goes on from the previous plan's velocity and acceleration at
// now instead of from rest with no acceleration again (which never got a robot going).
TEST(RobotPlanner, AReplanGoesOnFromThePreviousPlansStateWhileTheRobotFollowsIt) {
  const Eigen::Vector2d here(0.0, 0.0), rest(0.0, 0.0);
  const auto replan = [&](double tolerance, const Eigen::Vector2d& measured_velocity) {
    RobotPlannerOptions options = test_options();
    options.continuity_tolerance = tolerance;
    RobotPlanner planner(options);
    const Result<PlannerOutput> first = planner.plan(road_input(0, here, rest, rest, 4.0));
    EXPECT_TRUE(first.ok());
    const Result<PlannerOutput> second =
        planner.plan(road_input(kCycle, here, measured_velocity, rest, 4.0));
    EXPECT_TRUE(second.ok());
    return std::make_pair(*first, *second);
  };
  auto [first, second] = replan(0.3, rest);
  const Eigen::Vector2d a_then = first.plan.trajectory.acceleration_at(kCycle);
  ASSERT_GT(a_then.x(), 0.1);  // the first plan accelerates
  EXPECT_TRUE(second.continued_previous);
  EXPECT_TRUE(second.plan.trajectory.acceleration_at(kCycle).isApprox(a_then, 1e-9));
  EXPECT_TRUE(second.plan.trajectory.velocity_at(kCycle).isApprox(
      first.plan.trajectory.velocity_at(kCycle), 1e-9));
  // Off: from the measured rest again.
  std::tie(first, second) = replan(0.0, rest);
  EXPECT_FALSE(second.continued_previous);
  EXPECT_LT(second.plan.trajectory.acceleration_at(kCycle).norm(), 1e-9);
  // A robot that does not follow (0.5 m/s off the plan): from its measured state.
  std::tie(first, second) = replan(0.3, Eigen::Vector2d(0.0, 0.5));
  EXPECT_FALSE(second.continued_previous);
  EXPECT_TRUE(second.plan.trajectory.velocity_at(kCycle).isApprox(Eigen::Vector2d(0.0, 0.5), 1e-9));
  RobotPlannerOptions bad;
  bad.continuity_tolerance = -1.0;
  EXPECT_THROW(RobotPlanner{bad}, std::invalid_argument);
}

// A robot that drives against its plan's direction does not follow it, however close the two
// velocities are (here 0.1 m/s forward planned, 0.1 m/s backward measured): a car-like robot's
// tracking controller reverses to line up with a plan at an angle to its heading, and a plan
// kept as followed is ranked by where it says the robot goes, not where it goes.
TEST(RobotPlanner, ARobotDrivingAgainstItsPlanDoesNotFollowIt) {
  const Eigen::Vector2d here(0.0, 0.0), rest(0.0, 0.0), creep(0.1, 0.0);
  const auto continued = [&](const Eigen::Vector2d& measured_velocity) {
    RobotPlanner planner(test_options());
    EXPECT_TRUE(planner.plan(road_input(0, here, creep, rest, 4.0)).ok());
    const Eigen::Vector2d planned = planner.previous()->velocity_at(kCycle);
    EXPECT_GT(planned.x(), planner.options().safety.curvature_min_speed);
    EXPECT_LE((planned - measured_velocity).norm(), planner.options().continuity_tolerance);
    const Result<PlannerOutput> second =
        planner.plan(road_input(kCycle, here, measured_velocity, rest, 4.0));
    EXPECT_TRUE(second.ok());
    return second->continued_previous;
  };
  EXPECT_TRUE(continued(creep));
  EXPECT_FALSE(continued(-creep));
}

// The previous plan is kept only while the robot follows it: a robot its AEB stopped in a moving
// obstacle's way kept a plan that drove it out of the way, ranked safe, while it stood there
// until the obstacle hit it (Monte Carlo head_on 3975797959). Here the robot is measured at
// 1.5 m/s against its plan's 0.05 m/s: every plan from its state starts over the speed limit,
// and the previous plan, safe but not followed, is not kept.
TEST(RobotPlanner, APlanTheRobotDoesNotFollowIsNotKept) {
  RobotPlanner planner(test_options());
  const Eigen::Vector2d here(0.0, 0.0), rest(0.0, 0.0);
  ASSERT_TRUE(planner.plan(road_input(0, here, rest, rest, 4.0)).ok());
  const PlannedTrajectory first = *planner.previous();
  const Result<PlannerOutput> pushed = planner.plan(
      road_input(kCycle, first.position_at(kCycle), Eigen::Vector2d(1.5, 0.0), rest, 4.0));
  ASSERT_TRUE(pushed.ok());
  EXPECT_FALSE(pushed->continued_previous);
  EXPECT_EQ(pushed->plan.candidate_report.violation, Violation::kSpeed);
  EXPECT_NE(pushed->plan.outcome, PlanOutcome::kKeptPrevious);
}

TEST(RobotPlanner, AStopPlanBrakesFromTheMeasuredStateAndStandsPastTheCheckHorizon) {
  RobotPlanner planner(test_options());
  const Eigen::Vector2d v(kSpeed, 0.0), rest(0.0, 0.0);
  ASSERT_TRUE(planner.plan(road_input(0, rest, v, rest, planner.options().horizon_s)).ok());
  const std::uint64_t last_seq = planner.previous()->seq;
  // The state was measured 30 ms before now, at (1, 0) driving along +x.
  const TimeNs now = 4 * kCycle, at = now - 30'000'000;
  const Eigen::Vector2d p(1.0, 0.0);
  const SafetyLimits& limits = planner.options().safety;
  const Result<PlannedTrajectory> stop = planner.stop(p, v, rest, at, now, limits.max_acceleration);
  ASSERT_TRUE(stop.ok()) << stop.error().message;
  EXPECT_EQ(stop->seq, last_seq + 1);
  EXPECT_EQ(stop->start_time, at);
  EXPECT_TRUE(stop->position_at(at).isApprox(p, 1e-12));
  EXPECT_TRUE(stop->velocity_at(at).isApprox(v, 1e-12));
  // Braking along v, never faster and within the deceleration, then standing at least until the
  // check horizon after now.
  double speed = kSpeed;
  for (TimeNs t = at; t < stop->end_time(); t += 5'000'000) {
    EXPECT_NEAR(stop->position_at(t).y(), 0.0, 1e-12);
    EXPECT_LE(stop->velocity_at(t).norm(), speed + 1e-9) << "at +" << to_seconds(t - at) << " s";
    EXPECT_LE(stop->acceleration_at(t).norm(), 1.001 * limits.max_acceleration);
    speed = stop->velocity_at(t).norm();
  }
  const TimeNs horizon = now + from_seconds(limits.check_horizon_s);
  EXPECT_GE(stop->end_time(), horizon);
  EXPECT_LT(stop->velocity_at(horizon).norm(), 1e-9);
  const double stop_distance = stop->position_at(horizon).x() - p.x();
  EXPECT_GT(stop_distance, 0.0);
  EXPECT_LT(stop_distance, kSpeed * kSpeed / limits.max_acceleration);  // 2 x v^2 / (2 a)
  // A quick stop at three times the deceleration stops in a third of the distance.
  RobotPlanner quick_planner(test_options());
  const Result<PlannedTrajectory> quick =
      quick_planner.stop(p, v, rest, at, now, 3.0 * limits.max_acceleration);
  ASSERT_TRUE(quick.ok()) << quick.error().message;
  for (TimeNs t = at; t < quick->end_time(); t += 5'000'000) {
    EXPECT_LE(quick->acceleration_at(t).norm(), 1.001 * 3.0 * limits.max_acceleration);
  }
  EXPECT_NEAR(quick->position_at(horizon).x() - p.x(), stop_distance / 3.0, 1e-9);
  // It is the previous plan now: the next plan is numbered after it.
  EXPECT_EQ(planner.previous()->seq, stop->seq);
  const Result<PlannerOutput> next =
      planner.plan(road_input(now + kCycle, stop->position_at(now + kCycle), rest, rest, 1.0));
  ASSERT_TRUE(next.ok());
  EXPECT_EQ(next->plan.trajectory.seq, stop->seq + 1);

  // Refused, and nothing changes: a non-finite state, a state measured after now.
  const Eigen::Vector2d nan(std::nan(""), 0.0);
  const double a = limits.max_acceleration;
  EXPECT_FALSE(planner.stop(nan, v, rest, at, now, a).ok());
  EXPECT_FALSE(planner.stop(p, nan, rest, at, now, a).ok());
  EXPECT_FALSE(planner.stop(p, v, nan, at, now, a).ok());
  EXPECT_FALSE(planner.stop(p, v, rest, now + 1, now, a).ok());
  EXPECT_FALSE(planner.stop(p, v, rest, at, now, 0.0).ok());
  EXPECT_FALSE(planner.stop(p, v, rest, at, now, std::nan("")).ok());
  EXPECT_EQ(planner.previous()->seq, next->plan.trajectory.seq);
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

// A robot at rest whose goal lies 4 m behind it, to be reached driving forward: the first
// candidate breaks the acceleration limit (2.16 against 2.00 at +0.20 s; 2.30 at +0.12 s before
// the initial guess took the goal's distance into account, 2026-12-22). Restarted every cycle
// from the same guesses, the same candidate came back refused for 20 of 20 cycles (then) and
// the robot stood on its kept plan; continued from the refused candidate, the solve passes the
// check within a few cycles and the robot drives off.
TEST(RobotPlanner, ARefusedCandidateIsContinuedUntilOnePasses) {
  RobotPlannerOptions options = test_options();
  options.max_slow_down = 1.0;  // refused, not slowed (ACandidateOverTheAccelerationLimit...)
  RobotPlanner planner(options);
  const Eigen::Vector2d start(0.0, 0.0), zero(0.0, 0.0);
  Eigen::Vector2d p = start, v = zero, a = zero;
  planner.set_previous(braking_trajectory(p, v, a, 0, 2.0));
  int first_optimized = 0;
  bool continued = false;
  for (int cycle = 1; cycle <= 20; ++cycle) {
    PlannerInput input;
    input.now = cycle * kCycle;
    input.position = p;
    input.velocity = v;
    input.acceleration = a;
    input.goal_position = 4.0 * Eigen::Vector2d(std::cos(3.0), std::sin(3.0));
    input.goal_velocity = Eigen::Vector2d(0.3, 0.0);
    const Result<PlannerOutput> out = planner.plan(input);
    ASSERT_TRUE(out.ok()) << out.error().message;
    ASSERT_TRUE(out->solver_ok) << out->solver_error;
    continued = continued || out->initial_guess == InitialGuess::kRefusedCandidate;
    if (cycle == 1) {
      EXPECT_NE(out->plan.outcome, PlanOutcome::kOptimized);  // the situation this is about
    }
    if (out->plan.outcome == PlanOutcome::kOptimized && first_optimized == 0) {
      first_optimized = cycle;
    }
    const PlannedTrajectory& t = *planner.previous();  // followed exactly
    p = t.position_at(input.now + kCycle);
    v = t.velocity_at(input.now + kCycle);
    a = t.acceleration_at(input.now + kCycle);
  }
  EXPECT_TRUE(continued);
  EXPECT_GT(first_optimized, 0);
  EXPECT_LE(first_optimized, 8);
  EXPECT_GT((p - start).norm(), 0.02);  // it got going
}

// The same robot with slowing down on: the first candidate, over the acceleration limit, is
// taken slowed down in time: the same path, from rest, within the limits, passing the check.
TEST(RobotPlanner, ACandidateOverTheAccelerationLimitIsSlowedDown) {
  RobotPlanner planner(test_options());
  const Eigen::Vector2d zero(0.0, 0.0);
  planner.set_previous(braking_trajectory(zero, zero, zero, 0, 2.0));
  PlannerInput input;
  input.now = kCycle;
  input.goal_position = 4.0 * Eigen::Vector2d(std::cos(3.0), std::sin(3.0));
  input.goal_velocity = Eigen::Vector2d(0.3, 0.0);
  const Result<PlannerOutput> out = planner.plan(input);
  ASSERT_TRUE(out.ok()) << out.error().message;
  ASSERT_EQ(out->plan.candidate_report.violation, Violation::kAcceleration);
  ASSERT_EQ(out->plan.outcome, PlanOutcome::kSlowed);
  const PlannedTrajectory& candidate = out->candidate;
  const PlannedTrajectory& slowed = out->plan.trajectory;
  const double factor = slowed.total_duration() / candidate.total_duration();
  EXPECT_GT(factor, 1.0);
  EXPECT_LE(factor, planner.options().max_slow_down);
  const SafetyLimits& limits = planner.options().safety;
  for (double t = 0.0; t <= candidate.total_duration(); t += 0.01) {
    const TimeNs at = input.now + from_seconds(t), slow_at = input.now + from_seconds(factor * t);
    EXPECT_LT((slowed.position_at(slow_at) - candidate.position_at(at)).norm(), 1e-6) << t;
    EXPECT_LT((slowed.velocity_at(slow_at) - candidate.velocity_at(at) / factor).norm(), 1e-6) << t;
  }
  EXPECT_LT(slowed.velocity_at(input.now).norm(), 1e-12);
  EXPECT_TRUE(check_trajectory(slowed, input.now, {}, limits).ok());
  for (TimeNs t = input.now; t < input.now + from_seconds(limits.check_horizon_s); t += 5'000'000) {
    EXPECT_LE(slowed.acceleration_at(t).norm(), limits.max_acceleration * (1.0 + limits.tolerance));
  }
}

// yield_point: head-on (the obstacle coming down the robot's line, the robot facing it), the
// robot moves `reach` to the chosen side of the track and back along it by the S-bend's length
// sqrt(4 r s - s^2); crossing (the obstacle's track across the robot's heading), straight along
// its heading, no bend.
TEST(YieldPoint, SidewaysOutOfTheTrackAndOnAlongItForTheBend) {
  const double reach = 0.5, r = 0.3;
  const Eigen::Vector2d p(1.0, 2.0);
  const Eigen::Vector2d head_on_left =
      yield_point(p, 0.0, p + Eigen::Vector2d(2.0, 0.0), {-0.2, 0.0}, reach, 1, r);
  // The obstacle drives -x: its left is -y, and on along its track is -x.
  const double bend = std::sqrt(4.0 * r * reach - reach * reach);
  EXPECT_NEAR((head_on_left - p).x(), -bend, 1e-12);
  EXPECT_NEAR((head_on_left - p).y(), -reach, 1e-12);
  const Eigen::Vector2d head_on_right =
      yield_point(p, 0.0, p + Eigen::Vector2d(2.0, 0.0), {-0.2, 0.0}, reach, -1, r);
  EXPECT_NEAR((head_on_right - p).y(), reach, 1e-12);
  // Already 0.2 m to one side: the rest of the way on that side, the whole way plus 0.2 on the
  // other; never towards the track.
  const Eigen::Vector2d beside(1.0, 1.8);  // 0.2 m to the obstacle's left
  EXPECT_NEAR(yield_point(beside, 0.0, p + Eigen::Vector2d(2.0, 0.0), {-0.2, 0.0}, reach, 1, r).y(),
              p.y() - reach, 1e-12);
  EXPECT_NEAR(
      yield_point(beside, 0.0, p + Eigen::Vector2d(2.0, 0.0), {-0.2, 0.0}, reach, -1, r).y(),
      p.y() + reach, 1e-12);
  const Eigen::Vector2d far(1.0, 1.0);  // beyond reach on the left
  EXPECT_EQ(yield_point(far, 0.0, p + Eigen::Vector2d(2.0, 0.0), {-0.2, 0.0}, reach, 1, r), far);
  // Crossing: the obstacle drives +y across a robot heading +x.
  const Eigen::Vector2d crossing =
      yield_point(p, 0.0, p + Eigen::Vector2d(0.0, -1.0), {0.0, 0.3}, reach, 1, r);
  EXPECT_NEAR((crossing - p).x(), -reach, 1e-12);  // the obstacle's left is -x
  EXPECT_NEAR((crossing - p).y(), 0.0, 1e-12);
  // A heading unknown: the bend for the whole sideways move.
  const Eigen::Vector2d unknown =
      yield_point(p, std::nan(""), p + Eigen::Vector2d(0.0, -1.0), {0.0, 0.3}, reach, 1, r);
  EXPECT_NEAR((unknown - p).y(), bend, 1e-12);
}

// A robot standing in its column, its slot moving on ahead, and an obstacle of 0.15 m coming
// down the column at a walking robot's pace (Monte Carlo head_on 1147065948: the robots kept
// standing plans, every candidate to the slot running into the obstacle, until it hit them).
// Followed exactly, the planner's plans take the robot out of its way and past it: it never
// comes closer than d_thr_obs less the batch's tolerance (0.1 m) and ends beyond the obstacle,
// near its slot. Without yielding it is hit (or, standing unsafe before an obstacle coming
// closer, it backs away in front of it and never gets past).
TEST(RobotPlanner, AHeadOnObstacleIsYieldedToAndPassed) {
  const auto run = [](bool yield) {
    RobotPlannerOptions options = test_options();
    options.yield_to_obstacles = yield;
    RobotPlanner planner(options);
    const double speed = 0.25;
    TrackedObstacle obstacle{1, {2.5, 0.0}, {-0.15, 0.0}, 0.15};
    Eigen::Vector2d p(0.0, 0.0), v(0.0, 0.0), a(0.0, 0.0);
    double heading = 0.0;
    double closest = 1e9;
    for (int cycle = 0; cycle < 400; ++cycle) {
      PlannerInput input;
      input.now = cycle * kCycle;
      input.position = p;
      input.velocity = v;
      input.acceleration = a;
      input.heading = heading;
      // The slot: 0.6 m ahead of the robot's start, moving on at `speed` after 8 s.
      const double t_goal = to_seconds(input.now) + options.horizon_s;
      input.goal_position = Eigen::Vector2d(0.6 + speed * std::max(0.0, t_goal - 8.0), 0.0);
      input.goal_velocity = Eigen::Vector2d(t_goal > 8.0 ? speed : 0.0, 0.0);
      const std::vector<TrackedObstacle> obstacles = {obstacle};
      input.obstacles = &obstacles;
      input.obstacles_stamp = input.now;
      const Result<PlannerOutput> out = planner.plan(input);
      if (!out.ok()) return std::pair(-1.0, -1.0);
      const PlannedTrajectory& t = *planner.previous();
      const TimeNs next = input.now + kCycle;
      for (TimeNs s = input.now; s <= next; s += 5'000'000) {
        const Eigen::Vector2d q = obstacle.position + obstacle.velocity * to_seconds(s - input.now);
        closest = std::min(closest, (t.position_at(s) - q).norm() - obstacle.radius);
      }
      p = t.position_at(next);
      v = t.velocity_at(next);
      a = t.acceleration_at(next);
      if (v.norm() > 0.01) heading = std::atan2(v.y(), v.x());
      obstacle.position += obstacle.velocity * to_seconds(kCycle);
    }
    const double past = p.x() - obstacle.position.x();  // > 0: the robot is beyond it
    return std::pair(closest, past);
  };
  const auto [closest, past] = run(true);
  EXPECT_GE(closest, 0.30 - 0.1) << "past " << past;
  EXPECT_GT(past, 1.0);
  const auto [closest_standing, past_standing] = run(false);
  EXPECT_TRUE(closest_standing < 0.30 - 0.1 || past_standing < 0.0)
      << "closest " << closest_standing << ", past " << past_standing;
}

// A robot facing backwards (-x) on the straight road, reversing at 0.3 m/s towards its goal
// 2.5 m ahead (+x) and 0.5 m to the left of the road (the robot's right), follows the planner's
// plans exactly, in the gear it is in (it reverses while a plan points behind it, as the tracking
// controller does). Once it has reversed for turn_around_after_s it brakes and turns round
// forward, towards the goal's side (+y), and ends up facing its goal and driving at it. With a
// wall 0.45 m to the left of the road it turns the other way; it does not turn with
// turn_around_distance 0, nor between walls 0.45 m to either side, where either arc hits one.
TEST(RobotPlanner, ARobotReversingTowardsAFarGoalTurnsRound) {
  struct Run {
    int first_turn = -1;  // the cycle of the first kTurnAround
    double heading = 0.0;
    Eigen::Vector2d velocity;
    double min_y = 0.0, max_y = 0.0;
  };
  const auto run = [](double turn_around_distance, const std::vector<Eigen::Vector2d>& walls) {
    RobotPlannerOptions options = test_options();
    options.turn_around_distance = turn_around_distance;
    RobotPlanner planner(options);
    Eigen::Vector2d p(0.0, 0.0), v(0.3, 0.0), a(0.0, 0.0);
    Run result;
    result.heading = std::numbers::pi;
    for (int cycle = 0; cycle < 200; ++cycle) {
      PlannerInput input = road_input(cycle * kCycle, p, v, a, options.horizon_s);
      input.heading = result.heading;
      input.goal_position += Eigen::Vector2d(0.5, 0.5);
      if (!walls.empty()) input.static_points = &walls;
      const Result<PlannerOutput> out = planner.plan(input);
      EXPECT_TRUE(out.ok());
      if (!out.ok()) break;
      if (out->plan.outcome == PlanOutcome::kTurnAround && result.first_turn < 0) {
        result.first_turn = cycle;
      }
      const PlannedTrajectory& t = *planner.previous();
      const TimeNs next = input.now + kCycle;
      p = t.position_at(next);
      v = t.velocity_at(next);
      a = t.acceleration_at(next);
      result.min_y = std::min(result.min_y, p.y());
      result.max_y = std::max(result.max_y, p.y());
      if (v.norm() > 0.01) {
        const double along = std::atan2(v.y(), v.x());
        const bool reversing = std::cos(along - result.heading) < 0.0;
        result.heading = reversing ? along + std::numbers::pi : along;
      }
    }
    result.velocity = v;
    return result;
  };
  const auto wall_at = [](std::initializer_list<double> ys) {
    std::vector<Eigen::Vector2d> walls;
    for (double x = -4.0; x <= 12.0; x += 0.05) {
      for (const double y : ys) walls.emplace_back(x, y);
    }
    return walls;
  };
  const auto expect_turned = [](const Run& r) {
    const int after = static_cast<int>(test_options().turn_around_after_s / to_seconds(kCycle));
    EXPECT_GE(r.first_turn, after);
    EXPECT_LE(r.first_turn, after + 2);
    const Eigen::Vector2d facing(std::cos(r.heading), std::sin(r.heading));
    EXPECT_GT(facing.x(), std::cos(std::numbers::pi / 4.0)) << "heading " << r.heading;
    EXPECT_GT(r.velocity.dot(facing), 0.1) << "forward, not reversing";
  };
  const Run towards_goal = run(1.0, {});
  expect_turned(towards_goal);
  EXPECT_GT(towards_goal.max_y, 0.3);
  EXPECT_GT(towards_goal.min_y, -0.05);
  const Run other_way = run(1.0, wall_at({0.45}));
  expect_turned(other_way);
  EXPECT_LT(other_way.min_y, -0.3);

  const Run never = run(0.0, {});
  EXPECT_EQ(never.first_turn, -1);
  EXPECT_LT(std::cos(never.heading), 0.0) << "still facing backwards";
  EXPECT_EQ(run(1.0, wall_at({0.45, -0.45})).first_turn, -1);
}

// A turn round in progress is driven on while the robot follows it, and ends with reset() and
// with a stop plan (RobotPlanner::stop, an agent's fault): the next plan is no turn.
TEST(RobotPlanner, AResetOrAStopEndsATurnRound) {
  for (const bool by_stop : {false, true}) {
    RobotPlanner planner(test_options());
    Eigen::Vector2d p(0.0, 0.0), v(0.3, 0.0), a(0.0, 0.0);
    const auto input_at = [&](int cycle) {
      PlannerInput input = road_input(cycle * kCycle, p, v, a, 4.0);
      input.heading = std::numbers::pi;  // facing backwards, reversing towards the goal
      input.goal_position.x() += 0.5;
      return input;
    };
    const auto follow = [&](TimeNs next) {
      const PlannedTrajectory& t = *planner.previous();
      p = t.position_at(next);
      v = t.velocity_at(next);
      a = t.acceleration_at(next);
    };
    int cycle = 0;
    PlanOutcome outcome = PlanOutcome::kOptimized;
    for (; cycle < 40 && outcome != PlanOutcome::kTurnAround; ++cycle) {
      const Result<PlannerOutput> out = planner.plan(input_at(cycle));
      ASSERT_TRUE(out.ok());
      outcome = out->plan.outcome;
      follow((cycle + 1) * kCycle);
    }
    ASSERT_EQ(outcome, PlanOutcome::kTurnAround);
    const Result<PlannerOutput> on = planner.plan(input_at(cycle));
    ASSERT_TRUE(on.ok());
    EXPECT_EQ(on->plan.outcome, PlanOutcome::kTurnAround) << "driven on";
    follow((cycle + 1) * kCycle);
    ++cycle;
    if (by_stop) {
      const TimeNs now = cycle * kCycle;
      ASSERT_TRUE(planner.stop(p, v, a, now, now, 2.0).ok());
    } else {
      planner.reset();
    }
    const Result<PlannerOutput> after = planner.plan(input_at(cycle));
    ASSERT_TRUE(after.ok());
    EXPECT_NE(after->plan.outcome, PlanOutcome::kTurnAround) << (by_stop ? "stop" : "reset");
  }
}

// A robot at rest at the end of a blind alley 0.5 m wide, facing its end wall: both are inside
// d_thr_obs (0.25 m from the robot), the road's goal lies beyond the end wall, and every
// candidate comes closer to a wall (on the alley's axis, by symmetry, on into the end wall).
// Held for back_out_after_s, the robot backs out: straight back along its heading by
// back_out_distance, within back_out_speed and the acceleration limit, then standing. The
// back-out is driven to its end (the robot follows it), and it is not taken where it is not safe
// (the alley closed 0.4 m behind the robot) or the heading is not known.
TEST(RobotPlanner, ARobotHeldAtRestBacksOutWhereThatIsSafe) {
  RobotPlannerOptions options = test_options();
  std::vector<Eigen::Vector2d> alley;
  for (double y = -0.25; y <= 0.25 + 1e-9; y += 0.02) alley.emplace_back(0.25, y);
  for (double x = -1.5; x <= 0.25 + 1e-9; x += 0.02) {
    alley.emplace_back(x, 0.25);
    alley.emplace_back(x, -0.25);
  }
  std::vector<Eigen::Vector2d> closed = alley;
  for (double y = -0.25; y <= 0.25 + 1e-9; y += 0.02) closed.emplace_back(-0.4, y);
  const auto held_input = [&](TimeNs now) {
    PlannerInput input = road_input(now, {0.0, 0.0}, {0.0, 0.0}, {0.0, 0.0}, 4.0);
    input.heading = 0.0;
    input.static_points = &alley;
    return input;
  };
  const auto first_back_out = [&](double heading, const std::vector<Eigen::Vector2d>& points,
                                  PlannedTrajectory* back_out) -> TimeNs {
    RobotPlanner planner(options);
    for (int cycle = 0; cycle < 40; ++cycle) {
      PlannerInput input = held_input(cycle * kCycle);
      input.heading = heading;
      input.static_points = &points;
      const Result<PlannerOutput> out = planner.plan(input);
      EXPECT_TRUE(out.ok());
      if (!out.ok()) return -1;
      EXPECT_NE(out->plan.outcome, PlanOutcome::kOptimized) << "cycle " << cycle;
      if (out->plan.outcome == PlanOutcome::kBackOut) {
        if (back_out != nullptr) *back_out = out->plan.trajectory;
        return input.now;
      }
    }
    return -1;
  };
  PlannedTrajectory back_out;
  const TimeNs at = first_back_out(0.0, alley, &back_out);
  EXPECT_EQ(at, from_seconds(options.back_out_after_s));
  ASSERT_FALSE(back_out.pieces.empty());
  EXPECT_EQ(back_out.start_time, at);
  const TimeNs moved = at + from_seconds(back_out.pieces.front().duration);
  EXPECT_TRUE(
      back_out.position_at(moved).isApprox(Eigen::Vector2d(-options.back_out_distance, 0.0), 1e-9));
  for (TimeNs t = at; t <= back_out.end_time(); t += 5'000'000) {
    EXPECT_NEAR(back_out.position_at(t).y(), 0.0, 1e-12);
    EXPECT_LE(back_out.velocity_at(t).norm(), options.back_out_speed + 1e-9);
    EXPECT_LE(back_out.acceleration_at(t).norm(), options.safety.max_acceleration);
  }
  EXPECT_GE(back_out.end_time(), moved + from_seconds(options.safety.check_horizon_s));

  // Followed, it goes on to its end, whatever the candidates.
  RobotPlanner planner(options);
  TimeNs now = 0;
  for (;; now += kCycle) {
    const Result<PlannerOutput> out = planner.plan(held_input(now));
    ASSERT_TRUE(out.ok());
    if (out->plan.outcome == PlanOutcome::kBackOut) break;
    ASSERT_LT(now, from_seconds(5.0));
  }
  const PlannedTrajectory driven = *planner.previous();
  for (now += kCycle; now < moved; now += kCycle) {
    PlannerInput input = held_input(now);
    input.position = driven.position_at(now);
    input.velocity = driven.velocity_at(now);
    input.acceleration = driven.acceleration_at(now);
    const Result<PlannerOutput> out = planner.plan(input);
    ASSERT_TRUE(out.ok());
    EXPECT_EQ(out->plan.outcome, PlanOutcome::kBackOut) << "at " << to_seconds(now) << " s";
    EXPECT_EQ(out->plan.trajectory, driven);
  }

  EXPECT_EQ(first_back_out(0.0, closed, nullptr), -1);
  EXPECT_EQ(first_back_out(std::nan(""), alley, nullptr), -1);
}

// The log line names what was used and why the candidate was not: its violation with the numbers,
// or, for a candidate that passes the check, the tracked obstacle over the obstacle horizon.
TEST(DescribeFallback, NamesThePlanUsedAndWhyNotTheCandidate) {
  PlannerOutput output;
  output.solver_ok = true;
  EXPECT_EQ(describe_fallback(output, 0), "");
  output.plan.outcome = PlanOutcome::kKeptPrevious;
  EXPECT_EQ(describe_fallback(output, 0),
            "kept the previous plan: the candidate passes the check, but a tracked obstacle breaks "
            "its clearance within the obstacle horizon");
  output.plan.outcome = PlanOutcome::kBraking;
  output.plan.candidate_report =
      SafetyReport{Violation::kObstacleClearance, from_seconds(1.42), 0.291, 0.3};
  EXPECT_EQ(describe_fallback(output, 0),
            "braking: the candidate too close to an obstacle: 0.291 against 0.300 at +1.42 s");
  output.plan.outcome = PlanOutcome::kBackOut;
  EXPECT_EQ(describe_fallback(output, 0),
            "backing out: the candidate too close to an obstacle: 0.291 against 0.300 at +1.42 s");
  output.plan.candidate_report = SafetyReport{};  // a back-out driven on past a good candidate
  EXPECT_EQ(describe_fallback(output, 0),
            "backing out: on to the back-out's end (the candidate passes the check)");
  output.plan.outcome = PlanOutcome::kTurnAround;  // a turn driven on, the goal not yet ahead
  EXPECT_EQ(describe_fallback(output, 0),
            "turning round: on with the turn (the candidate passes the check)");
}

// The same reasons in a few words (the Monte Carlo's stuck robots count them).
TEST(DescribeFallback, RefusalReasonIsTheShortForm) {
  PlannerOutput output;
  output.solver_ok = true;
  EXPECT_EQ(refusal_reason(output), "");
  output.plan.outcome = PlanOutcome::kKeptPrevious;
  EXPECT_EQ(refusal_reason(output), "a tracked obstacle over the obstacle horizon");
  output.plan.outcome = PlanOutcome::kTurnAround;
  EXPECT_EQ(refusal_reason(output), "a manoeuvre in progress");
  output.plan.outcome = PlanOutcome::kKeptPrevious;
  output.plan.candidate_report =
      SafetyReport{Violation::kMovingObstacleClearance, from_seconds(1.0), 0.25, 0.3};
  EXPECT_EQ(refusal_reason(output), "too close to a moving obstacle");
  output.solver_ok = false;
  EXPECT_EQ(refusal_reason(output), "the solver failed");
}

// The names the trace log gives to where a cycle's optimisation started.
TEST(InitialGuess, HasAName) {
  EXPECT_EQ(to_string(InitialGuess::kWarmStart), "the warm start");
  EXPECT_EQ(to_string(InitialGuess::kSeedPath), "the seed path");
  EXPECT_EQ(to_string(InitialGuess::kStraightLine), "the straight line");
  EXPECT_EQ(to_string(InitialGuess::kGuidePath), "the guide path");
  EXPECT_EQ(to_string(InitialGuess::kRefusedCandidate), "the refused candidate");
}

}  // namespace
}  // namespace react::planning
