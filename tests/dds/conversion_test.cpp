// Conversion round trips for every message type, and each validation rule rejecting what it
// should while valid data passes.

#include "react/dds/conversion.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "samples.hpp"

namespace react::dds {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

const RobotRoster kFleet{1, 2, 3, 4, 5, 6, 7};

template <class Topic>
void expect_round_trip(const typename Topic::Sample& sample) {
  MessageOf_t<Topic> message;
  to_msg(sample, message);
  const std::optional<Rejection> rejection = check(message, kFleet);
  ASSERT_FALSE(rejection.has_value()) << rejection->detail;
  typename Topic::Sample back;
  from_msg(message, back);
  EXPECT_EQ(back, sample);
}

TEST(RoundTrip, Formation) { expect_round_trip<FormationTopic>(test::make_formation(4)); }
TEST(RoundTrip, Trajectory) { expect_round_trip<TrajectoryTopic>(test::make_trajectory(3, 9)); }
TEST(RoundTrip, RobotState) { expect_round_trip<RobotStateTopic>(test::make_robot_state(2, 5)); }
TEST(RoundTrip, LaserScan) { expect_round_trip<ScanTopic>(test::make_scan(1, 8)); }
TEST(RoundTrip, TrackedObstacles) { expect_round_trip<ObstaclesTopic>(test::make_obstacles(6)); }
TEST(RoundTrip, OccupancyGrid) { expect_round_trip<MapTopic>(test::make_map(123)); }
TEST(RoundTrip, AgentStatus) { expect_round_trip<AgentStatusTopic>(test::make_agent_status(7, 3)); }

TEST(RoundTrip, EmptyOptionalPartsSurvive) {
  Formation formation = test::make_formation(1);
  formation.seed_paths.clear();  // no assignment change: no seeds
  formation.seed_step = 0.0;
  expect_round_trip<FormationTopic>(formation);
  TrackedObstacles none = test::make_obstacles(1);
  none.obstacles.clear();
  expect_round_trip<ObstaclesTopic>(none);
}

TEST(RoundTrip, TrajectoryCoefficientLayoutIsXThenYPerPiece) {
  PlannedTrajectory t = test::make_trajectory(1, 1);
  msg::Trajectory m;
  to_msg(t, m);
  ASSERT_EQ(m.coefficients().size(), t.pieces.size() * 12);
  EXPECT_EQ(m.coefficients()[12 * 2 + 4], t.pieces[2].coefficients(0, 4));
  EXPECT_EQ(m.coefficients()[12 * 2 + 6 + 1], t.pieces[2].coefficients(1, 1));
}

TEST(RoundTrip, AgentStatusDetailIsTruncatedToItsBound) {
  AgentStatus status = test::make_agent_status(1, 1);
  status.detail = std::string(400, 'x');
  msg::AgentStatus m;
  to_msg(status, m);
  AgentStatus back;
  from_msg(m, back);
  EXPECT_EQ(back.detail, std::string(AgentStatus::kMaxDetailLength, 'x'));
}

// Converts `sample`, lets `mutate` break the message, and returns check()'s verdict.
template <class Sample, class Mutate>
std::optional<Rejection> check_mutated(const Sample& sample, Mutate mutate,
                                       const RobotRoster& roster = kFleet) {
  auto message = [&] {
    if constexpr (std::is_same_v<Sample, Formation>)
      return msg::Formation();
    else if constexpr (std::is_same_v<Sample, PlannedTrajectory>)
      return msg::Trajectory();
    else if constexpr (std::is_same_v<Sample, RobotState>)
      return msg::RobotState();
    else if constexpr (std::is_same_v<Sample, LaserScan>)
      return msg::LaserScan();
    else if constexpr (std::is_same_v<Sample, TrackedObstacles>)
      return msg::TrackedObstacles();
    else if constexpr (std::is_same_v<Sample, OccupancyGrid>)
      return msg::OccupancyGrid();
    else
      return msg::AgentStatus();
  }();
  to_msg(sample, message);
  mutate(message);
  return check(message, roster);
}

void expect_rejected(const std::optional<Rejection>& rejection, RejectReason reason,
                     const std::string& detail_part) {
  ASSERT_TRUE(rejection.has_value()) << "accepted, expected " << to_string(reason);
  EXPECT_EQ(rejection->reason, reason) << rejection->detail;
  EXPECT_NE(rejection->detail.find(detail_part), std::string::npos)
      << "'" << rejection->detail << "' does not mention '" << detail_part << "'";
}

// ---------------------------------------------------------------------------- trajectory rules

TEST(TrajectoryRules, RejectNonFiniteCoefficient) {
  expect_rejected(check_mutated(test::make_trajectory(1, 1),
                                [](msg::Trajectory& m) { m.coefficients()[5] = kNaN; }),
                  RejectReason::kNonFinite, "coefficients[5] is nan");
}

TEST(TrajectoryRules, RejectPieceCountThatDoesNotMatchCoefficients) {
  expect_rejected(check_mutated(test::make_trajectory(1, 1),
                                [](msg::Trajectory& m) { m.durations().push_back(0.5); }),
                  RejectReason::kInconsistentSize, "9 pieces need 108");
}

TEST(TrajectoryRules, RejectZeroPieces) {
  expect_rejected(check_mutated(test::make_trajectory(1, 1),
                                [](msg::Trajectory& m) {
                                  m.durations().clear();
                                  m.coefficients().clear();
                                }),
                  RejectReason::kInconsistentSize, "no pieces");
}

TEST(TrajectoryRules, RejectUnknownRobot) {
  expect_rejected(
      check_mutated(test::make_trajectory(1, 1), [](msg::Trajectory& m) { m.robot_id(42); }),
      RejectReason::kUnknownRobot, "robot_id = 42");
}

TEST(TrajectoryRules, RejectNonPositiveDuration) {
  expect_rejected(check_mutated(test::make_trajectory(1, 1),
                                [](msg::Trajectory& m) { m.durations()[3] = -0.1; }),
                  RejectReason::kNonPositiveDuration, "durations[3] must be > 0");
  expect_rejected(check_mutated(test::make_trajectory(1, 1),
                                [](msg::Trajectory& m) { m.durations()[0] = 0.0; }),
                  RejectReason::kNonPositiveDuration, "durations[0]");
  expect_rejected(check_mutated(test::make_trajectory(1, 1),
                                [](msg::Trajectory& m) { m.durations()[0] = kInf; }),
                  RejectReason::kNonFinite, "durations[0] is inf");
}

TEST(TrajectoryRules, RejectMorePiecesThanTheBound) {
  expect_rejected(check_mutated(test::make_trajectory(1, 1),
                                [](msg::Trajectory& m) {
                                  m.durations().assign(65, 0.1);
                                  m.coefficients().assign(65 * 12, 0.0);
                                }),
                  RejectReason::kInconsistentSize, "more than 64");
}

TEST(TrajectoryRules, RejectTimesOutOfRange) {
  expect_rejected(check_mutated(test::make_trajectory(1, 1),
                                [](msg::Trajectory& m) { m.durations()[0] = 4000.0; }),
                  RejectReason::kOutOfRange, "sum of durations");
  expect_rejected(
      check_mutated(test::make_trajectory(1, 1), [](msg::Trajectory& m) { m.start_time_ns(-5); }),
      RejectReason::kOutOfRange, "start_time_ns");
}

TEST(TrajectoryRules, AnyRosterAcceptsEveryRobot) {
  EXPECT_FALSE(check_mutated(
                   test::make_trajectory(1, 1), [](msg::Trajectory& m) { m.robot_id(4000); },
                   RobotRoster::any())
                   .has_value());
}

// ----------------------------------------------------------------------------- formation rules

TEST(FormationRules, RejectUnknownOrDuplicateSlotRobot) {
  expect_rejected(
      check_mutated(test::make_formation(1), [](msg::Formation& m) { m.slots()[2].robot_id(8); }),
      RejectReason::kUnknownRobot, "slots.robot_id[2] = 8");
  expect_rejected(
      check_mutated(test::make_formation(1), [](msg::Formation& m) { m.slots()[2].robot_id(1); }),
      RejectReason::kDuplicateId, "slots.robot_id[2] = 1 appears twice");
}

TEST(FormationRules, RejectNonFiniteGeometry) {
  expect_rejected(check_mutated(test::make_formation(1),
                                [](msg::Formation& m) { m.slots()[0].offset().y(kNaN); }),
                  RejectReason::kNonFinite, "slots.offset[0].y");
  expect_rejected(check_mutated(test::make_formation(1),
                                [](msg::Formation& m) { m.reference_path()[1].x(kInf); }),
                  RejectReason::kNonFinite, "reference_path[1].x is inf");
  expect_rejected(
      check_mutated(test::make_formation(1),
                    [](msg::Formation& m) { m.seed_paths()[3].waypoints()[2].x(kNaN); }),
      RejectReason::kNonFinite, "seed_paths[3].waypoints[2].x is nan");
}

TEST(FormationRules, RejectInconsistentSeeds) {
  expect_rejected(
      check_mutated(test::make_formation(1),
                    [](msg::Formation& m) { m.seed_paths()[4].waypoints().pop_back(); }),
      RejectReason::kInconsistentSize, "seed_paths[4] has 4 waypoints");
  expect_rejected(
      check_mutated(test::make_formation(1), [](msg::Formation& m) { m.seed_step_s(0.0); }),
      RejectReason::kNonPositiveDuration, "seed_step_s");
}

TEST(FormationRules, ColumnCountsThatDoNotFitAreNotWrappedToValidOnes) {
  Formation formation = test::make_formation(1);
  formation.columns = 65537;  // would wrap to 1 in 16 bits
  msg::Formation m;
  to_msg(formation, m);
  expect_rejected(check(m, kFleet), RejectReason::kOutOfRange, "columns");
}

TEST(FormationRules, RejectBadStructure) {
  expect_rejected(check_mutated(test::make_formation(1), [](msg::Formation& m) { m.columns(0); }),
                  RejectReason::kOutOfRange, "columns");
  expect_rejected(
      check_mutated(test::make_formation(1), [](msg::Formation& m) { m.formation_id(0); }),
      RejectReason::kOutOfRange, "formation_id");
  expect_rejected(
      check_mutated(test::make_formation(1), [](msg::Formation& m) { m.reference_speed(-0.1); }),
      RejectReason::kOutOfRange, "reference_speed");
  expect_rejected(check_mutated(test::make_formation(1),
                                [](msg::Formation& m) { m.reference_path().resize(1); }),
                  RejectReason::kInconsistentSize, "needs at least 2");
}

// ----------------------------------------------------------------------------- the other types

TEST(RobotStateRules, RejectNonFiniteAndUnknown) {
  expect_rejected(
      check_mutated(test::make_robot_state(1, 1), [](msg::RobotState& m) { m.pose().theta(kNaN); }),
      RejectReason::kNonFinite, "pose.theta is nan");
  expect_rejected(
      check_mutated(test::make_robot_state(1, 1), [](msg::RobotState& m) { m.speed(kInf); }),
      RejectReason::kNonFinite, "speed");
  expect_rejected(
      check_mutated(test::make_robot_state(1, 1), [](msg::RobotState& m) { m.robot_id(0); }),
      RejectReason::kUnknownRobot, "robot_id = 0");
  expect_rejected(
      check_mutated(test::make_robot_state(1, 1), [](msg::RobotState& m) { m.steering(2.0); }),
      RejectReason::kOutOfRange, "steering");
}

TEST(ScanRules, AcceptNoReturnButRejectNaNAndBadGeometry) {
  EXPECT_FALSE(check_mutated(test::make_scan(1, 1), [](msg::LaserScan& m) {
                 m.ranges()[1] = std::numeric_limits<float>::infinity();
               }).has_value());
  expect_rejected(check_mutated(test::make_scan(1, 1),
                                [](msg::LaserScan& m) {
                                  m.ranges()[10] = std::numeric_limits<float>::quiet_NaN();
                                }),
                  RejectReason::kNonFinite, "ranges[10] is nan");
  expect_rejected(
      check_mutated(test::make_scan(1, 1), [](msg::LaserScan& m) { m.ranges()[10] = -1.0F; }),
      RejectReason::kOutOfRange, "ranges[10]");
  expect_rejected(
      check_mutated(test::make_scan(1, 1), [](msg::LaserScan& m) { m.angle_increment(0.0F); }),
      RejectReason::kOutOfRange, "angle_increment");
  expect_rejected(
      check_mutated(test::make_scan(1, 1), [](msg::LaserScan& m) { m.range_max(0.01F); }),
      RejectReason::kOutOfRange, "range_max");
  expect_rejected(
      check_mutated(test::make_scan(1, 1), [](msg::LaserScan& m) { m.ranges().clear(); }),
      RejectReason::kInconsistentSize, "ranges is empty");
}

TEST(ObstacleRules, RejectBadRadiusDuplicateIdAndNonFinite) {
  expect_rejected(check_mutated(test::make_obstacles(1),
                                [](msg::TrackedObstacles& m) { m.obstacles()[1].radius(0.0); }),
                  RejectReason::kOutOfRange, "obstacles.radius[1]");
  expect_rejected(check_mutated(test::make_obstacles(1),
                                [](msg::TrackedObstacles& m) { m.obstacles()[2].id(1); }),
                  RejectReason::kDuplicateId, "obstacles.id[2] = 1");
  expect_rejected(
      check_mutated(test::make_obstacles(1),
                    [](msg::TrackedObstacles& m) { m.obstacles()[0].velocity().x(kNaN); }),
      RejectReason::kNonFinite, "obstacles.velocity[0].x");
}

TEST(MapRules, RejectSizeMismatchBadCellAndResolution) {
  expect_rejected(
      check_mutated(test::make_map(1), [](msg::OccupancyGrid& m) { m.cells().pop_back(); }),
      RejectReason::kInconsistentSize, "width x height = 180 x 100");
  expect_rejected(
      check_mutated(test::make_map(1), [](msg::OccupancyGrid& m) { m.cells()[7] = 101; }),
      RejectReason::kOutOfRange, "cells[7]");
  expect_rejected(
      check_mutated(test::make_map(1), [](msg::OccupancyGrid& m) { m.resolution(-0.05); }),
      RejectReason::kOutOfRange, "resolution");
  expect_rejected(
      check_mutated(test::make_map(1), [](msg::OccupancyGrid& m) { m.origin().x(kNaN); }),
      RejectReason::kNonFinite, "origin.x");
}

TEST(AgentStatusRules, RejectUnknownModeAndFaultBits) {
  expect_rejected(
      check_mutated(test::make_agent_status(1, 1),
                    [](msg::AgentStatus& m) { m.mode(static_cast<msg::AgentMode>(17)); }),
      RejectReason::kInvalidEnum, "mode = 17");
  expect_rejected(
      check_mutated(test::make_agent_status(1, 1), [](msg::AgentStatus& m) { m.faults(1U << 20); }),
      RejectReason::kInvalidEnum, "faults");
  expect_rejected(check_mutated(test::make_agent_status(1, 1),
                                [](msg::AgentStatus& m) { m.plan_time_ms(kNaN); }),
                  RejectReason::kNonFinite, "plan_time_ms");
  expect_rejected(check_mutated(test::make_agent_status(1, 1),
                                [](msg::AgentStatus& m) {
                                  m.planning_cycles(3);
                                  m.safety_fallbacks(4);
                                }),
                  RejectReason::kOutOfRange, "safety_fallbacks");
}

}  // namespace
}  // namespace react::dds
