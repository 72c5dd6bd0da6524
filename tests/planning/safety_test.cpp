#include "react/planning/safety.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace react::planning {
namespace {

// A straight line from `from` to `to` in `seconds`, one linear piece (constant velocity).
PlannedTrajectory line(Eigen::Vector2d from, Eigen::Vector2d to, double seconds, TimeNs start = 0) {
  QuinticPiece piece;
  piece.duration = seconds;
  piece.coefficients.col(0) = from;
  piece.coefficients.col(1) = (to - from) / seconds;
  PlannedTrajectory t;
  t.start_time = start;
  t.pieces = {piece};
  return t;
}

// The planner's obstacle clearance and horizons (default_planner_safety_limits without the robot
// distance): a 0.30 m clearance, everything checked 1.5 s ahead, tracked obstacles 4 s.
SafetyLimits tracked_obstacle_limits() {
  SafetyLimits limits;
  limits.min_obstacle_clearance = 0.30;
  limits.check_horizon_s = 1.5;
  limits.obstacle_horizon_s = 4.0;
  return limits;
}

TEST(SafetyCheck, AcceptsAClearTrajectory) {
  const std::vector<Eigen::Vector2d> points = {{5.0, 5.0}};
  SafetyEnvironment environment;
  environment.static_points = &points;
  EXPECT_TRUE(check_trajectory(line({0, 0}, {2, 0}, 4.0), 0, environment, {}).ok());
}

TEST(SafetyCheck, RejectsATrajectoryThroughAnObstacle) {
  const std::vector<Eigen::Vector2d> points = {{1.0, 0.05}};
  SafetyEnvironment environment;
  environment.static_points = &points;
  const SafetyReport report = check_trajectory(line({0, 0}, {2, 0}, 4.0), 0, environment, {});
  EXPECT_EQ(report.violation, Violation::kObstacleClearance);
  EXPECT_LT(report.value, 0.15);
  EXPECT_GT(report.time, 0);
}

TEST(SafetyCheck, ChecksOnlyUpToTheCheckHorizon) {
  // The obstacle is reached at t = 2 s: a 1.5 s check horizon from t = 0 does not see it, one
  // from t = 0.6 s does (the next cycles' checks), and so does checking to the end (0).
  const std::vector<Eigen::Vector2d> points = {{1.0, 0.05}};
  SafetyEnvironment environment;
  environment.static_points = &points;
  const PlannedTrajectory t = line({0, 0}, {2, 0}, 4.0);
  SafetyLimits limits;
  limits.check_horizon_s = 1.5;
  EXPECT_TRUE(check_trajectory(t, 0, environment, limits).ok());
  EXPECT_EQ(check_trajectory(t, from_seconds(0.6), environment, limits).violation,
            Violation::kObstacleClearance);
  limits.check_horizon_s = 0.0;
  EXPECT_EQ(check_trajectory(t, 0, environment, limits).violation, Violation::kObstacleClearance);
}

// Two robots that start 0.30 m apart (threshold 0.35 m), the other's plan closing in from
// behind at 0.1 m/s: a plan that drives away at 0.05 m/s comes closer than it started, but no
// closer than standing would: it passes. One that backs towards the other fails.
TEST(SafetyCheck, AlreadyTooCloseIsFineWhileNoCloserThanStanding) {
  const std::vector<PlannedTrajectory> others = {line({-0.30, 0.0}, {-0.10, 0.0}, 2.0)};
  SafetyEnvironment environment;
  environment.others = &others;
  SafetyLimits limits;
  limits.min_robot_distance = 0.35;
  EXPECT_TRUE(check_trajectory(line({0, 0}, {0.1, 0.0}, 2.0), 0, environment, limits).ok());
  EXPECT_EQ(check_trajectory(line({0, 0}, {-0.1, 0.0}, 2.0), 0, environment, limits).violation,
            Violation::kRobotDistance);
}

TEST(SafetyCheck, AlreadyTooCloseIsFineWhileGettingNoCloser) {
  // Another robot parked 0.30 m to the left (the threshold is 0.35 m) and a point 0.10 m to the
  // right (threshold 0.15 m): staying or driving on passes, moving towards either fails.
  const std::vector<PlannedTrajectory> others = {line({0.0, 0.30}, {0.0, 0.30}, 4.0)};
  const std::vector<Eigen::Vector2d> points = {{0.0, -0.10}};
  SafetyEnvironment environment;
  environment.others = &others;
  environment.static_points = &points;
  SafetyLimits limits;
  limits.min_robot_distance = 0.35;
  limits.min_obstacle_clearance = 0.15;
  EXPECT_TRUE(check_trajectory(line({0, 0}, {0, 0}, 1.0), 0, environment, limits).ok());
  EXPECT_EQ(check_trajectory(line({0, 0}, {0.0, 0.2}, 1.0), 0, environment, limits).violation,
            Violation::kRobotDistance);
  EXPECT_EQ(check_trajectory(line({0, 0}, {0.0, -0.05}, 1.0), 0, environment, limits).violation,
            Violation::kObstacleClearance);
  // Driving past both: the distances grow, then stay above the thresholds.
  EXPECT_TRUE(check_trajectory(line({0, 0}, {1.0, 0.0}, 2.0), 0, environment, limits).ok());
}

TEST(SafetyCheck, InsideTheClearanceTheRobotMayDriveAlongAWall) {
  // A wall sampled every 0.05 m along y = -0.10 (threshold 0.15 m): the robot starts inside the
  // clearance. Driving along it, each point ahead comes closer than it was, but none closer
  // than the nearest one already is: it passes (point by point it never could). Turning into
  // the wall fails.
  std::vector<Eigen::Vector2d> wall;
  for (int k = -20; k <= 60; ++k) wall.emplace_back(0.05 * k, -0.10);
  SafetyEnvironment environment;
  environment.static_points = &wall;
  SafetyLimits limits;
  limits.min_obstacle_clearance = 0.15;
  EXPECT_TRUE(check_trajectory(line({0, 0}, {1.5, 0.0}, 3.0), 0, environment, limits).ok());
  const SafetyReport into =
      check_trajectory(line({0, 0}, {1.5, -0.05}, 3.0), 0, environment, limits);
  EXPECT_EQ(into.violation, Violation::kObstacleClearance);
  EXPECT_LT(into.value, 0.10 - limits.static_approach_tolerance);
}

TEST(SafetyCheck, ComingCloserToStaticPointsByLessThanTheToleranceIsNoApproach) {
  // 0.2978 m from a point (threshold 0.30 m), a plan that first moves 0.25 mm towards it and
  // then away: within the default static_approach_tolerance of 1 mm it passes; with none it is
  // refused, and a robot standing there would have every plan refused.
  const std::vector<Eigen::Vector2d> points = {{0.0, -0.2978}};
  SafetyEnvironment environment;
  environment.static_points = &points;
  SafetyLimits limits;
  limits.min_obstacle_clearance = 0.30;
  QuinticPiece dip;  // y(t) = -0.002 t + 0.004 t^2: down 0.25 mm by t = 0.25 s, then up
  dip.duration = 2.0;
  dip.coefficients.col(1) = Eigen::Vector2d(0.0, -0.002);
  dip.coefficients.col(2) = Eigen::Vector2d(0.0, 0.004);
  PlannedTrajectory t;
  t.pieces = {dip};
  EXPECT_TRUE(check_trajectory(t, 0, environment, limits).ok());
  limits.static_approach_tolerance = 0.0;
  EXPECT_EQ(check_trajectory(t, 0, environment, limits).violation, Violation::kObstacleClearance);
}

TEST(SafetyCheck, RejectsAMovingObstacleOnTheWay) {
  // The obstacle crosses the robot's line at x = 1 when the robot gets there (t = 2 s).
  const std::vector<TrackedObstacle> obstacles = {{1, {1.0, -1.0}, {0.0, 0.5}, 0.1}};
  SafetyEnvironment environment;
  environment.obstacles = &obstacles;
  EXPECT_EQ(check_trajectory(line({0, 0}, {2, 0}, 4.0), 0, environment, {}).violation,
            Violation::kMovingObstacleClearance);
}

TEST(SafetyCheck, RejectsCrossingRobots) {
  const std::vector<PlannedTrajectory> others = {line({1, -1}, {1, 1}, 4.0)};
  SafetyEnvironment environment;
  environment.others = &others;
  EXPECT_EQ(check_trajectory(line({0, 0}, {2, 0}, 4.0), 0, environment, {}).violation,
            Violation::kRobotDistance);
}

TEST(SafetyCheck, RejectsLimitViolations) {
  SafetyLimits limits;
  limits.max_speed = 0.4;
  EXPECT_EQ(check_trajectory(line({0, 0}, {2, 0}, 4.0), 0, {}, limits).violation,
            Violation::kSpeed);  // 0.5 m/s
  EXPECT_EQ(check_trajectory(PlannedTrajectory{}, 0, {}, limits).violation, Violation::kNonFinite);
}

TEST(BrakingTrajectory, StandsAfterTheStopForTheHold) {
  const PlannedTrajectory braking =
      braking_trajectory({1.0, 2.0}, {0.6, 0.0}, Eigen::Vector2d::Zero(), 0, 2.0, 1.5);
  ASSERT_EQ(braking.pieces.size(), 2u);
  const TimeNs stop = from_seconds(braking.pieces[0].duration);
  EXPECT_NEAR(to_seconds(braking.end_time() - stop), 1.5, 1e-9);
  for (const double t : {0.0, 0.7, 1.5}) {
    EXPECT_TRUE(braking.position_at(stop + from_seconds(t)).isApprox(braking.position_at(stop)));
    EXPECT_LT(braking.velocity_at(stop + from_seconds(t)).norm(), 1e-9);
  }
}

TEST(BrakingTrajectory, StopsFromTheCurrentStateWithinTheDeceleration) {
  const Eigen::Vector2d p(1.0, 2.0);
  const Eigen::Vector2d v(0.6, 0.0);
  const TimeNs now = from_seconds(3.0);
  const PlannedTrajectory braking = braking_trajectory(p, v, Eigen::Vector2d::Zero(), now, 2.0);
  EXPECT_TRUE(braking.position_at(now).isApprox(p));
  EXPECT_TRUE(braking.velocity_at(now).isApprox(v));
  const TimeNs end = braking.end_time();
  EXPECT_LT(braking.velocity_at(end).norm(), 1e-9);
  for (TimeNs t = now; t <= end; t += from_seconds(0.01)) {
    EXPECT_LE(braking.acceleration_at(t).norm(), 2.0 + 1e-9);
    EXPECT_GE(braking.velocity_at(t).x(), -1e-9) << "never reverses";
  }
}

// From rest at (1, 2) facing +y, a left turn of 150 degrees on a 0.32 m circle over 4 s: on the
// circle to within a millimetre all the way, its curvature within 3 % of 1 / radius wherever the
// safety check measures it (from 0.05 m/s), rest at both ends, facing 240 degrees at the end,
// and at the quintic profile's peak speed; a right turn mirrors it.
TEST(ArcTrajectory, FollowsTheCircleFromRestToRest) {
  const Eigen::Vector2d from(1.0, 2.0);
  const double heading = std::numbers::pi / 2.0, radius = 0.32, duration = 4.0;
  for (const double side : {1.0, -1.0}) {
    const double turn = side * 150.0 * std::numbers::pi / 180.0;
    const TimeNs now = from_seconds(3.0);
    const PlannedTrajectory arc = arc_trajectory(from, heading, radius, turn, duration, now);
    ASSERT_EQ(arc.pieces.size(), 8u);
    EXPECT_EQ(arc.start_time, now);
    EXPECT_NEAR(to_seconds(arc.end_time() - now), duration, 1e-9);
    const Eigen::Vector2d centre = from + side * radius * Eigen::Vector2d(-1.0, 0.0);
    double peak = 0.0;
    for (TimeNs t = now; t <= arc.end_time(); t += from_seconds(0.01)) {
      EXPECT_NEAR((arc.position_at(t) - centre).norm(), radius, 1e-3);
      const Eigen::Vector2d v = arc.velocity_at(t), a = arc.acceleration_at(t);
      peak = std::max(peak, v.norm());
      if (v.norm() >= 0.05) {
        const double kappa = (v.x() * a.y() - v.y() * a.x()) / std::pow(v.norm(), 3);
        EXPECT_NEAR(kappa, side / radius, 0.03 / radius) << "at " << to_seconds(t - now) << " s";
      }
    }
    EXPECT_NEAR(peak, 1.875 * std::abs(turn) * radius / duration, 1e-3);
    EXPECT_TRUE(arc.position_at(now).isApprox(from, 1e-12));
    for (const TimeNs t : {now, arc.end_time()}) {
      EXPECT_LT(arc.velocity_at(t).norm(), 1e-12);
      EXPECT_LT(arc.acceleration_at(t).norm(), 1e-12);
    }
    const Eigen::Vector2d end = arc.position_at(arc.end_time());
    const double end_heading = heading + turn;
    const Eigen::Vector2d expected =
        centre +
        radius * Eigen::Vector2d(side * std::sin(end_heading), -side * std::cos(end_heading));
    EXPECT_TRUE(end.isApprox(expected, 1e-9)) << end.transpose();
    const Eigen::Vector2d late = arc.velocity_at(arc.end_time() - from_seconds(0.5)).normalized();
    EXPECT_NEAR(late.x(), std::cos(end_heading), 0.05);
    EXPECT_NEAR(late.y(), std::sin(end_heading), 0.05);
  }
}

TEST(ChooseSafeTrajectory, KeepsThePreviousOneOrBrakes) {
  const std::vector<Eigen::Vector2d> wall = {{1.0, 0.0}};
  SafetyEnvironment environment;
  environment.static_points = &wall;
  const PlannedTrajectory into_wall = line({0, 0}, {2, 0}, 4.0);
  const PlannedTrajectory aside = line({0, 0}, {0, 2}, 4.0);

  const SafePlan kept =
      choose_safe_trajectory(into_wall, aside, {0, 0}, {0, 0.5}, {0, 0}, 0, environment, {});
  EXPECT_EQ(kept.outcome, PlanOutcome::kKeptPrevious);
  EXPECT_EQ(kept.candidate_report.violation, Violation::kObstacleClearance);
  EXPECT_EQ(kept.trajectory, aside);

  const SafePlan braking =
      choose_safe_trajectory(into_wall, into_wall, {0, 0}, {0.5, 0}, {0, 0}, 0, environment, {});
  EXPECT_EQ(braking.outcome, PlanOutcome::kBraking);
  EXPECT_LT(braking.trajectory.velocity_at(braking.trajectory.end_time()).norm(), 1e-9);

  const SafePlan fine =
      choose_safe_trajectory(aside, std::nullopt, {0, 0}, {0, 0.5}, {0, 0}, 0, environment, {});
  EXPECT_EQ(fine.outcome, PlanOutcome::kOptimized);
}

TEST(ChooseSafeTrajectory, WithNothingSafeTheLeastSevereThenTheLatestFirstViolation) {
  // At 1 m/s towards a point 0.3 m ahead, braking (2 m/s^2, a quintic stop 0.47 m on) runs
  // through the point within 0.3 s. A candidate that creeps up to the point is as deep into
  // its clearance only after 4 s, and within it only after 2 s: less severe, it is taken.
  const std::vector<Eigen::Vector2d> wall = {{0.3, 0.0}};
  SafetyEnvironment environment;
  environment.static_points = &wall;
  const PlannedTrajectory creep = line({0, 0}, {0.3, 0.0}, 4.0);
  const SafePlan plan =
      choose_safe_trajectory(creep, std::nullopt, {0, 0}, {1.0, 0}, {0, 0}, 0, environment, {});
  ASSERT_EQ(plan.candidate_report.violation, Violation::kObstacleClearance);
  EXPECT_EQ(plan.outcome, PlanOutcome::kLeastUnsafe);
  EXPECT_EQ(plan.trajectory, creep);
  // Severity: 0.15 m deep at 4 s, (0.15 m) / (4 s + 0.5 s).
  EXPECT_NEAR(clearance_severity(creep, 0, environment, {}), 0.15 / 4.5, 1e-9);
  // A candidate that fails at once (twice the speed limit) and runs through the point as soon
  // as braking does leaves braking in place.
  const SafePlan braking = choose_safe_trajectory(line({0, 0}, {1.2, 0.0}, 0.6), std::nullopt,
                                                  {0, 0}, {1.0, 0}, {0, 0}, 0, environment, {});
  EXPECT_EQ(braking.candidate_report.violation, Violation::kSpeed);
  EXPECT_EQ(braking.outcome, PlanOutcome::kBraking);
  // One that fails at once too but stops 0.1 m on, out of the point's clearance, is taken: a
  // speed limit broken weighs less than a clearance.
  const PlannedTrajectory short_stop = line({0, 0}, {0.1, 0.0}, 0.05);
  const SafePlan stop = choose_safe_trajectory(short_stop, std::nullopt, {0, 0}, {1.0, 0}, {0, 0},
                                               0, environment, {});
  EXPECT_EQ(stop.candidate_report.violation, Violation::kSpeed);
  EXPECT_EQ(clearance_severity(short_stop, 0, environment, {}), 0.0);
  EXPECT_EQ(stop.outcome, PlanOutcome::kLeastUnsafe);
  EXPECT_EQ(stop.trajectory, short_stop);
}

// Braking stands for the check horizon; the standing is checked against the tracked obstacles,
// not the other robots: they see the braking trajectory and plan round the robot that stands.
// (Checked against them too, robots stopped among others whose plans passed close found
// nothing safe, drove on the least unsafe plans into each other and jammed under their AEBs:
// transition with the obstacle crossing at the goal, in the harness and as processes.)
TEST(ChooseSafeTrajectory, BrakingStandsAndTheOtherRobotsPlanRoundIt) {
  const std::vector<PlannedTrajectory> others = {line({-1.0, 0.3}, {1.0, 0.3}, 2.0)};
  SafetyEnvironment environment;
  environment.others = &others;
  SafetyLimits limits;
  limits.min_robot_distance = 0.35;
  limits.check_horizon_s = 1.5;
  const PlannedTrajectory too_fast = line({0, 0}, {0, -2.4}, 2.0);  // 1.2 m/s
  const SafePlan plan = choose_safe_trajectory(too_fast, std::nullopt, {0, 0}, {0, 0}, {0, 0}, 0,
                                               environment, limits);
  EXPECT_EQ(plan.candidate_report.violation, Violation::kSpeed);
  EXPECT_EQ(plan.outcome, PlanOutcome::kBraking);
  ASSERT_EQ(plan.trajectory.pieces.size(), 2u);  // the stop and the standing
  // The other robot passes 0.3 m from where it stands, 1 s on: the standing alone fails the
  // check against it.
  EXPECT_FALSE(check_trajectory(plan.trajectory, 0, environment, limits).ok());
}

TEST(ChooseSafeTrajectory, WithAnObstacleComingFromBehindTheRobotGetsOutOfItsWay) {
  // A disc (radius 0.1 m) closing in from 0.45 m behind at 0.5 m/s on a robot at 0.2 m/s:
  // braking holds the robot in its way until it is hit. A candidate that drives off at
  // 1.2 m/s breaks the speed limit at once, but never comes into the clearance: it is taken.
  // (Ranked by the first violation alone, braking stayed: its clearance broken 0.4 s on is
  // later than the candidate's speed now.)
  const std::vector<TrackedObstacle> obstacles = {
      TrackedObstacle{1, {-0.45, 0.0}, {0.5, 0.0}, 0.1}};
  SafetyEnvironment environment;
  environment.obstacles = &obstacles;
  const PlannedTrajectory drive_off = line({0, 0}, {4.8, 0.0}, 4.0);
  const SafePlan plan =
      choose_safe_trajectory(drive_off, std::nullopt, {0, 0}, {0.2, 0}, {0, 0}, 0, environment, {});
  EXPECT_EQ(plan.candidate_report.violation, Violation::kSpeed);
  EXPECT_EQ(plan.outcome, PlanOutcome::kLeastUnsafe);
  EXPECT_EQ(plan.trajectory, drive_off);
  // Braking stands 2 cm on, where the disc runs it over (held as choose_safe_trajectory does).
  const PlannedTrajectory brake = braking_trajectory({0, 0}, {0.2, 0}, {0, 0}, 0, 2.0, 1.5);
  EXPECT_NEAR(brake.position_at(from_seconds(1.5)).x(), 0.019, 1e-3);
  EXPECT_GT(clearance_severity(brake, 0, environment, {}), 0.15 / (1.5 + 0.5));
  EXPECT_EQ(clearance_severity(drive_off, 0, environment, {}), 0.0);
}

// The head-on case: a robot stands (its previous plan) where a disc coming head-on at 0.3 m/s
// reaches it 2.5 s on, beyond the 1.5 s check horizon. Its candidate steps aside but ends
// 5 mm inside a wall point's clearance. Over the obstacle horizon standing is far less safe
// (0.45 m deep 4 s on) than the candidate (5 mm, 1 s on): the candidate is taken. Without the
// obstacle horizon the standing plan passes and the robot stays in the obstacle's way.
TEST(ChooseSafeTrajectory, HeadOnObstacleTheRobotStepsAsideRatherThanStandInItsWay) {
  const std::vector<TrackedObstacle> obstacles = {
      TrackedObstacle{1, {1.2, 0.0}, {-0.3, 0.0}, 0.15}};
  const std::vector<Eigen::Vector2d> wall = {{0.0, 0.6 + 0.295}};
  SafetyEnvironment environment;
  environment.obstacles = &obstacles;
  environment.static_points = &wall;
  SafetyLimits limits = tracked_obstacle_limits();
  const PlannedTrajectory standing = line({0, 0}, {0, 0}, 4.0);
  const PlannedTrajectory aside = line({0, 0}, {0, 0.6}, 1.0);
  ASSERT_TRUE(check_trajectory(standing, 0, environment, limits).ok());
  ASSERT_EQ(check_trajectory(aside, 0, environment, limits).violation,
            Violation::kObstacleClearance);
  EXPECT_NEAR(unsafety(standing, 0, environment, limits).clearance, 0.45 / 4.5, 1e-3);
  EXPECT_NEAR(unsafety(aside, 0, environment, limits).clearance, 0.005 / 1.5, 1e-3);

  const SafePlan plan =
      choose_safe_trajectory(aside, standing, {0, 0}, {0, 0}, {0, 0}, 0, environment, limits);
  EXPECT_EQ(plan.outcome, PlanOutcome::kLeastUnsafe);
  EXPECT_EQ(plan.trajectory, aside);

  limits.obstacle_horizon_s = 0.0;
  const SafePlan short_sighted =
      choose_safe_trajectory(aside, standing, {0, 0}, {0, 0}, {0, 0}, 0, environment, limits);
  EXPECT_EQ(short_sighted.outcome, PlanOutcome::kKeptPrevious);
}

// Between equal clearances the limits decide: a candidate 10 % over the speed limit's slack now
// is 0.1 / 0.5 s over; its clearances are kept. It loses to a safe kept plan and wins over one
// whose clearance breaks.
TEST(Unsafety, LimitsRankOnlyBetweenEqualClearances) {
  SafetyLimits limits;
  const double speed = 1.1 * limits.max_speed * (1.0 + limits.tolerance);
  const PlannedTrajectory fast = line({0, 0}, {speed, 0}, 1.0);
  EXPECT_EQ(check_trajectory(fast, 0, {}, limits).violation, Violation::kSpeed);
  const Unsafety u = unsafety(fast, 0, {}, limits);
  EXPECT_EQ(u.clearance, 0.0);
  EXPECT_NEAR(u.limits, 0.1 / 0.5, 1e-9);
  EXPECT_TRUE(unsafety(line({0, 0}, {0.5, 0}, 1.0), 0, {}, limits).zero());
  EXPECT_TRUE(std::isinf(unsafety(PlannedTrajectory{}, 0, {}, limits).clearance));
  EXPECT_TRUE((Unsafety{0.0, 0.2}).less_than(Unsafety{0.001, 0.0}));
  EXPECT_TRUE((Unsafety{0.0, 0.1}).less_than(Unsafety{0.0, 0.2}));
  EXPECT_FALSE((Unsafety{0.0, 0.1}).less_than(Unsafety{0.0, 0.1}));
}

// An obstacle already inside the robot's clearance and still coming at it (a slow one driving
// into a formation parked at its goal, Monte Carlo mixed 2902430985): standing breaks the
// clearance as it comes closer, unlike standing beside another robot, which plans round it; a
// plan that moves away from it ranks as less unsafe than standing, and standing is refused.
TEST(Unsafety, StandingWhileATrackedObstacleComesCloserIsUnsafe) {
  const std::vector<TrackedObstacle> obstacles = {
      TrackedObstacle{1, {-0.4, 0.0}, {0.15, 0.0}, 0.15}};
  SafetyEnvironment environment;
  environment.obstacles = &obstacles;
  SafetyLimits limits = tracked_obstacle_limits();
  const PlannedTrajectory standing = line({0, 0}, {0, 0}, 4.0);
  const PlannedTrajectory away = line({0, 0}, {0, 0.8}, 2.0);
  EXPECT_EQ(check_trajectory(standing, 0, environment, limits).violation,
            Violation::kMovingObstacleClearance);
  const Unsafety stand = unsafety(standing, 0, environment, limits);
  EXPECT_GT(stand.clearance, 0.0);
  EXPECT_TRUE(unsafety(away, 0, environment, limits).less_than(stand));
  // Another robot's plan doing the same: standing is no worse than where it starts.
  const std::vector<PlannedTrajectory> others = {line({-0.3, 0.0}, {0.3, 0.0}, 4.0)};
  SafetyEnvironment robots;
  robots.others = &others;
  limits.min_robot_distance = 0.35;
  EXPECT_TRUE(check_trajectory(standing, 0, robots, limits).ok());
}

}  // namespace
}  // namespace react::planning
