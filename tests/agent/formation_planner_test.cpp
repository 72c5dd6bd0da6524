// FormationPlanner's goal: a robot at its slot makes room for one held off its own, and one ahead
// of its slot waits for it.
#include "react/agent/formation_planner.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <utility>
#include <vector>

#include "react/planning/safety.hpp"

namespace react::agent {
namespace {

constexpr double kStep = 0.05;  // [s], the 20 Hz planning cycle
constexpr double kPi = std::numbers::pi;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Robot 1's slot at (0, 0), robot 2's at (0, 1), the reference at the end of its route (the
// centre stands at the origin).
Formation standing_formation() {
  Formation f;
  f.id = 1;
  f.columns = 2;
  f.slots = {{1, Eigen::Vector2d(0.0, 0.0)}, {2, Eigen::Vector2d(0.0, 1.0)}};
  f.reference_path = {{-1.0, 0.0}, {0.0, 0.0}};
  f.reference_speed = 0.25;
  f.reference_arc_length = 1.0;
  return f;
}

// Robot 2 standing at `at` from `now` on.
PlannedTrajectory standing(const Eigen::Vector2d& at, TimeNs now) {
  PlannedTrajectory t = planning::rest_to_rest_trajectory(at, at, 4.0, now);
  t.robot_id = 2;
  t.formation_id = 1;
  return t;
}

struct Rig {
  explicit Rig(const planning::RobotPlannerOptions& o) {
    Result<FormationPlanner> created = FormationPlanner::create(o, 0.15);
    EXPECT_TRUE(created.ok()) << created.error().message;
    planner.emplace(std::move(created).value());
    EXPECT_TRUE(planner->set_formation(standing_formation()).ok());
  }
  // One cycle at `now` with robot 1 at `position` (heading along x, at rest) and robot 2's plan.
  planning::PlannerOutput plan(TimeNs now, const Eigen::Vector2d& position,
                               const PlannedTrajectory& other) {
    PlanningInputs in;
    in.now = now;
    in.state.pose.position = position;
    const std::vector<PlannedTrajectory> others{other};
    in.others = others;
    Result<planning::PlannerOutput> out = planner->plan(in);
    EXPECT_TRUE(out.ok()) << out.error().message;
    return out.ok() ? std::move(out).value() : planning::PlannerOutput{};
  }
  std::optional<FormationPlanner> planner;
};

planning::RobotPlannerOptions options(int robot) {
  planning::RobotPlannerOptions o;
  o.robot_id = robot;
  o.solver.time_cap_s = 1.0;  // deterministic: the iteration cap ends every solve
  return o;
}

TimeNs at(int cycle) { return from_seconds(kStep * cycle); }

// Robot 2 stands 0.45 m from robot 1 and 1.1 m from its own slot: once it has stood there
// give_way_after_s, robot 1, at its slot, takes its goal out to d_thr_wmr + penalty_margin +
// give_way_room from robot 2; before that, and without give_way_room, its goal is its slot.
TEST(FormationPlanner, ARobotBoxedInBySettledOnesGetsRoom) {
  const planning::RobotPlannerOptions o = options(1);
  const Eigen::Vector2d other(0.45, 0.0);
  const double room = o.d_thr_wmr + o.penalty_margin + o.give_way_room;
  const int held = static_cast<int>(o.give_way_after_s / kStep);

  Rig rig(o);
  for (int k = 0; k < held; ++k) {
    const planning::PlannerOutput out =
        rig.plan(at(k), Eigen::Vector2d::Zero(), standing(other, 0));
    ASSERT_FALSE(out.goal_adjusted) << "cycle " << k;
  }
  const planning::PlannerOutput out =
      rig.plan(at(held + 1), Eigen::Vector2d::Zero(), standing(other, 0));
  EXPECT_TRUE(out.goal_adjusted);
  EXPECT_NEAR((out.goal - other).norm(), room, 1e-9);
  EXPECT_LT(out.goal.x(), 0.0) << "away from robot 2";

  planning::RobotPlannerOptions never = o;
  never.give_way_room = 0.0;
  Rig without(never);
  for (int k = 0; k <= held + 1; ++k) {
    EXPECT_FALSE(without.plan(at(k), Eigen::Vector2d::Zero(), standing(other, 0)).goal_adjusted);
  }
}

// The room lasts while robot 2 is off its slot, moving or not, and ends at its slot.
TEST(FormationPlanner, TheRoomLastsUntilTheHeldRobotIsAtItsSlot) {
  const planning::RobotPlannerOptions o = options(1);
  const int held = static_cast<int>(o.give_way_after_s / kStep) + 1;
  Rig rig(o);
  for (int k = 0; k <= held; ++k)
    rig.plan(at(k), Eigen::Vector2d::Zero(), standing({0.45, 0.0}, 0));
  // Driving off towards its slot at (0, 1), still 0.55 m from it: room.
  PlannedTrajectory driving =
      planning::rest_to_rest_trajectory({0.45, 0.0}, {0.0, 1.0}, 4.0, at(held));
  driving.robot_id = 2;
  EXPECT_TRUE(rig.plan(at(held + 10), Eigen::Vector2d::Zero(), driving).goal_adjusted);
  // At its slot: none, and standing off it again starts the wait over.
  EXPECT_FALSE(
      rig.plan(at(held + 11), Eigen::Vector2d::Zero(), standing({0.0, 1.0}, 0)).goal_adjusted);
  EXPECT_FALSE(
      rig.plan(at(held + 12), Eigen::Vector2d::Zero(), standing({0.45, 0.0}, 0)).goal_adjusted);
}

// A robot that is not at its own slot (farther than give_way_distance) gives no room: both on
// their way, neither holds back for the other.
TEST(FormationPlanner, ARobotOffItsOwnSlotGivesNoRoom) {
  const planning::RobotPlannerOptions o = options(1);
  const int held = static_cast<int>(o.give_way_after_s / kStep) + 1;
  Rig rig(o);
  const Eigen::Vector2d me(-0.5, 0.0);
  for (int k = 0; k <= held; ++k) {
    EXPECT_FALSE(rig.plan(at(k), me, standing({-0.05, 0.0}, 0)).goal_adjusted) << "cycle " << k;
  }
}

// Robot 1's slot 2 m behind the virtual centre, which drives along x at 0.25 m/s from the
// origin at t = 0.
Formation driving_formation() {
  Formation f;
  f.id = 1;
  f.columns = 1;
  f.slots = {{1, Eigen::Vector2d(-2.0, 0.0)}};
  f.reference_path = {{0.0, 0.0}, {20.0, 0.0}};
  f.reference_speed = 0.25;
  return f;
}

// A car-like robot ahead of its slot does not back up to meet it: where the slot at the end of
// the horizon is still behind the robot and coming at it, the robot stops (from rest: where it
// stands) and lets the slot come (a whole run: MonteCarlo.ARobotAheadOfItsSlotWaitsForIt). A
// slot behind that stands, or one the robot faces, is driven to.
TEST(FormationPlanner, ARobotAheadOfItsSlotWaitsForIt) {
  const planning::RobotPlannerOptions o = options(1);
  const double horizon = o.horizon_s;
  Result<FormationPlanner> created = FormationPlanner::create(o, 0.15);
  ASSERT_TRUE(created.ok()) << created.error().message;
  FormationPlanner planner = std::move(created).value();
  ASSERT_TRUE(planner.set_formation(driving_formation()).ok());
  const auto goal_of = [&](const Eigen::Vector2d& position, double heading, double speed) {
    PlanningInputs in;
    in.now = 0;
    in.state.pose.position = position;
    in.state.pose.heading = heading;
    in.state.speed = speed;
    Result<planning::PlannerOutput> out = planner.plan(in);
    EXPECT_TRUE(out.ok()) << out.error().message;
    return out.ok() ? out->goal : Eigen::Vector2d(kNaN, kNaN);
  };
  const Eigen::Vector2d slot_at_horizon(-2.0 + 0.25 * horizon, 0.0);  // (-1, 0)
  // At rest 1 m ahead of it, facing along the route: it waits where it stands.
  EXPECT_NEAR((goal_of({0.0, 0.3}, 0.0, 0.0) - Eigen::Vector2d(0.0, 0.3)).norm(), 0.0, 1e-9);
  // Driving on at 0.4 m/s: it stops ahead, v^2 / a_max on.
  const double on = 0.4 * 0.4 / o.max_acceleration;
  EXPECT_NEAR((goal_of({0.0, 0.3}, 0.0, 0.4) - Eigen::Vector2d(on, 0.3)).norm(), 0.0, 1e-9);
  // Facing the slot (turned round): it drives to it.
  EXPECT_NEAR((goal_of({0.0, 0.3}, kPi, 0.0) - slot_at_horizon).norm(), 0.0, 1e-9);
  // Backing up already at 0.2 m/s, facing along the route: it stops, v |v| / a_max back.
  const double back = 0.2 * 0.2 / o.max_acceleration;
  EXPECT_NEAR((goal_of({0.0, 0.3}, 0.0, -0.2) - Eigen::Vector2d(-back, 0.3)).norm(), 0.0, 1e-9);
  // Behind the slot's place at the end of the horizon: its slot.
  EXPECT_NEAR((goal_of({-1.5, 0.3}, 0.0, 0.0) - slot_at_horizon).norm(), 0.0, 1e-9);
  // A formation at its goal (its centre at the end of the path): the slot stands, and the robot
  // beyond it backs up to it.
  Formation arrived = driving_formation();
  arrived.id = 2;
  arrived.reference_arc_length = 20.0;
  ASSERT_TRUE(planner.set_formation(arrived).ok());
  EXPECT_NEAR((goal_of({19.0, 0.0}, 0.0, 0.0) - Eigen::Vector2d(18.0, 0.0)).norm(), 0.0, 1e-9);
}

TEST(FormationPlanner, RefusesBadGiveWayOptions) {
  for (const auto& [distance, room] : {std::pair{0.0, 0.25}, {0.3, -0.1}, {0.3, std::nan("")}}) {
    planning::RobotPlannerOptions o = options(1);
    o.give_way_distance = distance;
    o.give_way_room = room;
    EXPECT_FALSE(FormationPlanner::create(o, 0.15).ok()) << distance << " " << room;
  }
}

}  // namespace
}  // namespace react::agent
