#include "react/vehicle/aeb.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

#include "react/trajectory/minco.hpp"
#include "react/vehicle/bicycle_model.hpp"
#include "react/vehicle/footprint.hpp"
#include "react/vehicle/tracking_controller.hpp"

namespace react::vehicle {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kFront = 0.185;  // front of the body ahead of the rear axle (0.22 - 0.035)
constexpr double kMargin = 0.03;  // AebOptions' default
constexpr TimeNs kCycle = 20'000'000;

VehicleState ego(double x, double y, double heading, double speed, double steering = 0.0) {
  VehicleState s;
  s.pose.position = {x, y};
  s.pose.heading = heading;
  s.speed = speed;
  s.steering = steering;
  return s;
}

RobotState robot(RobotId id, double x, double y, double heading, double speed, TimeNs stamp = 0) {
  RobotState r;
  r.robot_id = id;
  r.stamp = stamp;
  r.pose.position = {x, y};
  r.pose.heading = heading;
  r.speed = speed;
  return r;
}

TrackedObstacle obstacle(double x, double y, double vx, double vy, double radius) {
  TrackedObstacle o;
  o.position = {x, y};
  o.velocity = {vx, vy};
  o.radius = radius;
  return o;
}

// Inputs at time 0 with the controller asking for the ego's current speed and steering.
AebInputs inputs_for(const VehicleState& state) {
  AebInputs in;
  in.ego = state;
  in.command.speed = state.speed;
  in.command.steering = state.steering;
  return in;
}

TimeToCollision ttc(const AebInputs& in) { return time_to_collision(in, {}, {}); }

EmergencyBrake brake() {
  auto created = EmergencyBrake::create(VehicleOptions{});
  EXPECT_TRUE(created.ok());
  return *created;
}

// A row of scan points from `from` to `to` every 2 cm.
std::vector<Eigen::Vector2d> wall(Eigen::Vector2d from, Eigen::Vector2d to) {
  std::vector<Eigen::Vector2d> points;
  const int n = static_cast<int>(std::ceil((to - from).norm() / 0.02));
  for (int i = 0; i <= n; ++i) points.push_back(from + (to - from) * i / n);
  return points;
}

TEST(Aeb, TimeToAStaticPointAheadIsGapMinusMarginOverSpeed) {
  const std::vector<Eigen::Vector2d> points = {{5.0, 5.0}, {kFront + 0.4, 0.0}};
  AebInputs in = inputs_for(ego(0, 0, 0, 0.5));
  in.scan_points = points;
  const TimeToCollision t = ttc(in);
  EXPECT_NEAR(t.ttc, (0.4 - kMargin) / 0.5, 1e-9);
  EXPECT_EQ(t.kind, ThreatKind::kScanPoint);
  EXPECT_EQ(t.index, 1u);
  EXPECT_EQ(t.ignored, 0u);
}

TEST(Aeb, HeadOnRobotBrakes) {
  // Nose to nose at 0.5 m/s each: the fronts close at 1 m/s.
  EmergencyBrake aeb = brake();
  AebInputs in = inputs_for(ego(0, 0, 0, 0.5));
  std::vector<RobotState> others = {robot(2, 2 * kFront + 0.63, 0.0, kPi, 0.5)};
  in.robots = others;
  AebDecision d = aeb.update(in);
  EXPECT_NEAR(d.ttc.ttc, 0.63 - kMargin, 1e-9);  // 0.6 s: not yet
  EXPECT_EQ(d.ttc.kind, ThreatKind::kRobot);
  EXPECT_FALSE(d.braking);
  EXPECT_EQ(d.command.speed, 0.5);
  EXPECT_FALSE(d.command.emergency_stop);

  others[0].pose.position.x() = 2 * kFront + 0.43;  // 0.4 s
  in.now = kCycle;
  others[0].stamp = in.now;
  d = aeb.update(in);
  EXPECT_NEAR(d.ttc.ttc, 0.4, 1e-9);
  EXPECT_TRUE(d.braking);
  EXPECT_TRUE(d.engaged);
  EXPECT_TRUE(d.command.emergency_stop);
  EXPECT_EQ(d.command.speed, 0.0);
  EXPECT_EQ(d.command.steering, 0.0);
}

TEST(Aeb, ObstacleComingAtTheRobotBrakesAndIsPredictedFromItsStamp) {
  AebInputs in = inputs_for(ego(0, 0, 0, 0.5));
  in.now = from_seconds(10.0);
  const std::vector<TrackedObstacle> obstacles = {
      obstacle(kFront + kMargin + 0.1 + 0.5, 0.0, -0.5, 0.0, 0.1)};
  in.obstacles = obstacles;
  in.obstacles_stamp = in.now;
  EXPECT_NEAR(ttc(in).ttc, 0.5, 1e-9);  // 0.5 m at 1 m/s closing
  EXPECT_EQ(ttc(in).kind, ThreatKind::kObstacle);
  in.obstacles_stamp = in.now - from_seconds(0.2);  // it has moved 0.1 m closer since
  EXPECT_NEAR(ttc(in).ttc, 0.4, 1e-9);
  EXPECT_TRUE(brake().update(in).braking);
}

// Braking must help (aeb.hpp): an obstacle catching up from behind, or a robot closing in on
// the ego's tail, reaches the ego at rest sooner than the moving ego; braking would hold the
// robot in its way until it is hit. They are no threat; the same ones ahead, head-on, are.
TEST(Aeb, ObjectsThatBrakingCannotEscapeAreNoThreat) {
  EmergencyBrake aeb = brake();
  AebInputs in = inputs_for(ego(0, 0, 0, 0.1));
  const double rear = 0.035;  // the body's rear behind the rear axle (VehicleOptions)
  const std::vector<TrackedObstacle> behind = {obstacle(-rear - 0.1 - 0.2, 0.0, 0.5, 0.0, 0.1)};
  in.obstacles = behind;
  TimeToCollision t = ttc(in);
  EXPECT_TRUE(std::isinf(t.ttc)) << t.ttc;
  EXPECT_TRUE(t.braking_cannot_help);
  EXPECT_FALSE(aeb.update(in).braking);
  // The robot at rest: still nothing braking can do, the AEB lets the command through.
  in = inputs_for(ego(0, 0, 0, 0.0));
  in.command.speed = 0.5;
  in.obstacles = behind;
  EXPECT_FALSE(aeb.update(in).braking);
  EXPECT_EQ(aeb.update(in).command.speed, 0.5);
  // A robot closing in on the tail at 0.5 m/s.
  in = inputs_for(ego(0, 0, 0, 0.1));
  const std::vector<RobotState> tailgating = {robot(2, -rear - kFront - 0.1, 0.0, 0.0, 0.5)};
  in.robots = tailgating;
  t = ttc(in);
  EXPECT_TRUE(std::isinf(t.ttc)) << t.ttc;
  EXPECT_TRUE(t.braking_cannot_help);

  // Ahead and coming at the ego: at rest it arrives later, braking helps.
  in = inputs_for(ego(0, 0, 0, 0.1));
  const std::vector<TrackedObstacle> ahead = {obstacle(kFront + 0.1 + 0.2, 0.0, -0.5, 0.0, 0.1)};
  in.obstacles = ahead;
  t = ttc(in);
  EXPECT_LT(t.ttc, 0.5);
  EXPECT_FALSE(t.braking_cannot_help);
  EXPECT_TRUE(brake().update(in).braking);
}

// A robot the AEB has stopped tracks its stop plan with commands of a few mm/s either way. An
// obstacle coming at it from ahead and to the side reaches it at rest a few ms later than on
// such a creeping arc: braking gains under one sample step there, no help, and the AEB does not
// brake for it (held, it would release after its hold; its planner can take the robot out of
// the way). Driving at the obstacle, braking gains far more than a step: a threat.
TEST(Aeb, BrakingThatDelaysTheContactByLessThanAStepCannotHelp) {
  AebInputs in = inputs_for(ego(0, 0, 0.161, 0.0, -0.489));
  in.command.speed = -0.011;
  in.command.steering = -0.494;
  const std::vector<TrackedObstacle> coming = {obstacle(0.229, 0.338, -0.168, -0.189, 0.162)};
  in.obstacles = coming;
  TimeToCollision t = ttc(in);
  EXPECT_TRUE(std::isinf(t.ttc)) << t.ttc;
  EXPECT_TRUE(t.braking_cannot_help);
  EmergencyBrake aeb = brake();
  for (int cycle = 0; cycle < 5; ++cycle) {
    in.command.speed = cycle % 2 == 0 ? -0.011 : 0.004;
    in.now = cycle * kCycle;
    in.obstacles_stamp = in.now;
    EXPECT_FALSE(aeb.update(in).braking) << cycle;
  }
  // Driving at it, braking delays the contact by far more than a step: a threat.
  in = inputs_for(ego(0, 0, std::atan2(0.338, 0.229), 0.3));
  in.obstacles = coming;
  t = ttc(in);
  EXPECT_LT(t.ttc, 1.0);
  EXPECT_FALSE(t.braking_cannot_help);
}

TEST(Aeb, CrossingRobotBrakes) {
  // A robot from the right heading for the point the ego reaches at the same time.
  EmergencyBrake aeb = brake();
  AebInputs in = inputs_for(ego(0, 0, 0, 0.5));
  const std::vector<RobotState> others = {robot(2, 0.5, -0.45, kPi / 2.0, 0.5)};
  in.robots = others;
  const AebDecision d = aeb.update(in);
  EXPECT_EQ(d.ttc.kind, ThreatKind::kRobot);
  EXPECT_GT(d.ttc.ttc, 0.2);
  EXPECT_LT(d.ttc.ttc, 0.5);
  EXPECT_TRUE(d.braking);
}

TEST(Aeb, CrossingRobotThatHasPassedBeforeTheEgoArrivesIsNoThreat) {
  // Faster and earlier: clear of the ego's lane before the ego gets there.
  AebInputs in = inputs_for(ego(0, 0, 0, 0.5));
  const std::vector<RobotState> others = {robot(2, 0.8, -0.25, kPi / 2.0, 1.0)};
  in.robots = others;
  EXPECT_TRUE(std::isinf(ttc(in).ttc));
  EXPECT_FALSE(brake().update(in).braking);
}

TEST(Aeb, ObjectsBesideThePathAreNoThreat) {
  AebInputs in = inputs_for(ego(0, 0, 0, 1.0));
  // A wall 5.5 cm beside the body (more than the 3 cm margin), a disc 5.5 cm off the other side.
  const std::vector<Eigen::Vector2d> points = wall({-1.0, 0.15}, {3.0, 0.15});
  const std::vector<TrackedObstacle> obstacles = {obstacle(0.8, -0.25, 0.0, 0.0, 0.1)};
  in.scan_points = points;
  in.obstacles = obstacles;
  EXPECT_TRUE(std::isinf(ttc(in).ttc));
  EXPECT_FALSE(brake().update(in).braking);
  // 1.5 cm beside breaks the margin: the wall ahead closes in on the front corner.
  const std::vector<Eigen::Vector2d> tight = wall({-1.0, 0.11}, {3.0, 0.11});
  in.scan_points = tight;
  EXPECT_LT(ttc(in).ttc, 0.1);
}

TEST(Aeb, ObjectsMovingAwayAreNoThreat) {
  AebInputs in = inputs_for(ego(0, 0, 0, 0.5));
  const std::vector<TrackedObstacle> faster = {obstacle(kFront + 0.15, 0.0, 0.8, 0.0, 0.1)};
  in.obstacles = faster;
  EXPECT_TRUE(std::isinf(ttc(in).ttc));
  const std::vector<TrackedObstacle> same = {obstacle(kFront + 0.15, 0.0, 0.5, 0.0, 0.1)};
  in.obstacles = same;  // inside the margin of nothing, constant distance
  EXPECT_TRUE(std::isinf(ttc(in).ttc));
  const std::vector<RobotState> leaving = {robot(2, 0.0, -0.5, -kPi / 2.0, 0.5)};
  in.obstacles = {};
  in.robots = leaving;
  EXPECT_TRUE(std::isinf(ttc(in).ttc));
  EXPECT_FALSE(brake().update(in).braking);
}

TEST(Aeb, ParallelRobotIsNoThreat) {
  AebInputs in = inputs_for(ego(0, 0, 0, 0.5));
  // The next column at 0.3 m and a robot 0.35 m behind, both in formation.
  const std::vector<RobotState> others = {robot(2, 0.0, 0.3, 0.0, 0.5),
                                          robot(3, -0.35, 0.0, 0.0, 0.5)};
  in.robots = others;
  EXPECT_TRUE(std::isinf(ttc(in).ttc));
  EXPECT_FALSE(brake().update(in).braking);
}

TEST(Aeb, ScanPointsOfAKnownRobotFollowItsMotion) {
  // The robot ahead in the same column, 0.35 m between rear axles (13 cm between bodies), at
  // the same speed. The scan sees its rear face; as static points they would be 0.2 s away.
  AebInputs in = inputs_for(ego(0, 0, 0, 0.5));
  in.now = from_seconds(1.0);
  const std::vector<Eigen::Vector2d> rear_face = wall({0.35 - 0.035, -0.09}, {0.315, 0.09});
  std::vector<RobotState> others = {robot(2, 0.35, 0.0, 0.0, 0.5, in.now)};
  in.scan_points = rear_face;
  in.robots = others;
  EXPECT_TRUE(std::isinf(ttc(in).ttc));
  EXPECT_FALSE(brake().update(in).braking);
  // A stale state (0.5 s old) explains nothing: the points count as static and the AEB brakes.
  others[0].stamp = in.now - from_seconds(0.5);
  others[0].pose.position.x() = 0.35 - 0.25;  // where it was then
  const AebDecision d = brake().update(in);
  EXPECT_EQ(d.ttc.kind, ThreatKind::kScanPoint);
  EXPECT_TRUE(d.braking);
}

TEST(Aeb, PredictsAlongTheCurrentArc) {
  // Full left steering: R = L / tan(0.5) = 0.275 m.
  const std::vector<Eigen::Vector2d> ahead = {{0.45, 0.0}};
  const std::vector<Eigen::Vector2d> on_arc = {{0.275, 0.275}};
  AebInputs straight = inputs_for(ego(0, 0, 0, 0.5));
  AebInputs turning = inputs_for(ego(0, 0, 0, 0.5, 0.5));
  straight.scan_points = ahead;
  turning.scan_points = ahead;
  EXPECT_NEAR(ttc(straight).ttc, (0.45 - kFront - kMargin) / 0.5, 1e-9);
  EXPECT_TRUE(std::isinf(ttc(turning).ttc));
  straight.scan_points = on_arc;
  turning.scan_points = on_arc;
  EXPECT_TRUE(std::isinf(ttc(straight).ttc));
  EXPECT_LT(ttc(turning).ttc, 0.5);
}

TEST(Aeb, PredictsWithTheCommandedSpeedWhenItIsLarger) {
  // At rest 5 cm from a wall: no threat while the controller asks for nothing, a threat when it
  // asks to drive into the wall, none when it drives away from a wall behind.
  const std::vector<Eigen::Vector2d> front = wall({kFront + 0.05, -0.3}, {kFront + 0.05, 0.3});
  const std::vector<Eigen::Vector2d> rear = wall({-0.035 - 0.02, -0.3}, {-0.055, 0.3});
  AebInputs in = inputs_for(ego(0, 0, 0, 0.0));
  in.scan_points = front;
  EXPECT_TRUE(std::isinf(ttc(in).ttc));
  in.command.speed = 0.3;
  EXPECT_NEAR(ttc(in).ttc, (0.05 - kMargin) / 0.3, 1e-9);
  in.scan_points = rear;  // 2 cm behind, inside the margin, but getting farther
  EXPECT_TRUE(std::isinf(ttc(in).ttc));
  in.command.emergency_stop = true;  // an emergency stop command predicts no motion
  in.scan_points = front;
  EXPECT_TRUE(std::isinf(ttc(in).ttc));
}

TEST(Aeb, HysteresisNoChattering) {
  // A static point 0.33 m ahead: TTC = 0.3 m / v. The TTC is made to jump around both
  // thresholds every cycle; the AEB engages once and releases once.
  EmergencyBrake aeb = brake();
  const std::vector<Eigen::Vector2d> point = {{kFront + 0.33, 0.0}};
  int engaged = 0, released = 0;
  bool was_braking = false;
  TimeNs now = 0;
  TimeNs released_at = -1;
  const auto cycle = [&](double target_ttc) {
    AebInputs in = inputs_for(ego(0, 0, 0, 0.3 / target_ttc));
    in.now = now;
    in.scan_points = point;
    const AebDecision d = aeb.update(in);
    EXPECT_NEAR(d.ttc.ttc, target_ttc, 1e-9);
    if (d.braking && !was_braking) ++engaged;
    if (!d.braking && was_braking) {
      ++released;
      released_at = now;
    }
    EXPECT_EQ(d.engaged, d.braking && !was_braking);
    was_braking = d.braking;
    now += kCycle;
  };
  // Around the brake threshold (0.5 s): engages on the first cycle under it, then holds.
  for (int i = 0; i < 50; ++i) cycle(i % 2 == 0 ? 0.46 : 0.55);
  EXPECT_EQ(engaged, 1);
  EXPECT_TRUE(was_braking);
  // Around the release threshold (0.8 s): the clear stretch restarts each time: holds.
  for (int i = 0; i < 50; ++i) cycle(i % 2 == 0 ? 0.9 : 0.7);
  EXPECT_EQ(released, 0);
  // Clear for good: released once the way has been clear for min_hold_s = 0.5 s.
  const TimeNs clear_from = now;
  for (int i = 0; i < 50; ++i) cycle(0.9);
  EXPECT_EQ(released, 1);
  EXPECT_EQ(released_at, clear_from + from_seconds(0.5));
  // Between the thresholds nothing happens.
  for (int i = 0; i < 50; ++i) cycle(i % 2 == 0 ? 0.55 : 0.9);
  EXPECT_EQ(engaged, 1);
  EXPECT_EQ(released, 1);
}

// Closed loop: the controller drives the robot at 0.5 m/s along a straight reference through a
// wall; the AEB between controller and model stops it short of the wall and keeps it stopped
// (the controller still pushes) without releasing and re-braking.
TEST(Aeb, ClosedLoopStopsShortOfAWallAndStaysStopped) {
  QuinticPiece piece;
  piece.duration = 10.0;
  piece.coefficients(0, 1) = 0.5;
  PlannedTrajectory reference;
  reference.pieces = {piece};
  const std::vector<Eigen::Vector2d> points = wall({1.5, -0.5}, {1.5, 0.5});
  const BicycleModel model = *BicycleModel::create(VehicleOptions{});
  TrackingController controller = *TrackingController::create(VehicleOptions{});
  EmergencyBrake aeb = brake();
  VehicleState state = ego(0, 0, 0, 0.5);
  int engagements = 0, releases = 0;
  bool was_braking = false;
  double min_clearance = kInf;
  for (TimeNs t = 0; t <= from_seconds(6.0); t += kCycle) {
    AebInputs in;
    in.now = t;
    in.ego = state;
    in.command = controller.update(state, reference, t).command;
    in.scan_points = points;
    const AebDecision d = aeb.update(in);
    engagements += d.braking && !was_braking;
    releases += !d.braking && was_braking;
    was_braking = d.braking;
    state = *model.step(state, d.command, to_seconds(kCycle));
    for (const Eigen::Vector2d& p : points) {
      min_clearance = std::min(min_clearance, signed_distance(footprint_at(state.pose, {}), p));
    }
  }
  EXPECT_EQ(engagements, 1);
  EXPECT_EQ(releases, 0);
  EXPECT_EQ(state.speed, 0.0);
  // Brakes 0.5 s (0.25 m) + margin before the wall, stops in 0.5^2 / (2 a_max) = 6 cm plus one
  // cycle of travel: about 0.2 m short.
  EXPECT_GT(min_clearance, 0.15);
  EXPECT_LT(min_clearance, 0.3);
}

TEST(Aeb, ClosedLoopHeadOnBothRobotsStop) {
  const BicycleModel model = *BicycleModel::create(VehicleOptions{});
  struct Agent {
    PlannedTrajectory reference;
    TrackingController controller = *TrackingController::create(VehicleOptions{});
    EmergencyBrake aeb = brake();
    VehicleState state;
  };
  std::vector<Agent> agents(2);
  for (int i = 0; i < 2; ++i) {
    const double sign = i == 0 ? 1.0 : -1.0;
    QuinticPiece piece;
    piece.duration = 10.0;
    piece.coefficients(0, 0) = i == 0 ? 0.0 : 2.0;
    piece.coefficients(0, 1) = 0.5 * sign;
    agents[i].reference.pieces = {piece};
    agents[i].state = ego(piece.coefficients(0, 0), 0.0, i == 0 ? 0.0 : kPi, 0.5);
  }
  double min_clearance = kInf;
  for (TimeNs t = 0; t <= from_seconds(5.0); t += kCycle) {
    std::vector<RobotState> states(2);
    for (int i = 0; i < 2; ++i) {
      states[i].robot_id = static_cast<RobotId>(i + 1);
      states[i].stamp = t;
      assign_to(agents[i].state, states[i]);
    }
    std::vector<VehicleCommand> commands(2);
    for (int i = 0; i < 2; ++i) {
      AebInputs in;
      in.now = t;
      in.ego = agents[i].state;
      in.command = agents[i].controller.update(agents[i].state, agents[i].reference, t).command;
      in.robots = states;
      in.self_id = static_cast<RobotId>(i + 1);
      commands[i] = agents[i].aeb.update(in).command;
    }
    for (int i = 0; i < 2; ++i) {
      agents[i].state = *model.step(agents[i].state, commands[i], to_seconds(kCycle));
    }
    min_clearance =
        std::min(min_clearance, signed_distance(footprint_at(agents[0].state.pose, {}),
                                                footprint_at(agents[1].state.pose, {})));
  }
  EXPECT_TRUE(agents[0].aeb.braking());
  EXPECT_TRUE(agents[1].aeb.braking());
  EXPECT_EQ(agents[0].state.speed, 0.0);
  EXPECT_EQ(agents[1].state.speed, 0.0);
  // The first to see TTC < 0.5 s brakes with 0.53 m between them; the other then sees a robot
  // slowing down, its TTC stays above the threshold until the first has stopped and it brakes
  // 0.28 m away, stopping 7 cm later (measured 0.215 m).
  EXPECT_GT(min_clearance, 0.15);
}

// The TTC against an independent brute-force search: the same rule (aeb.hpp) evaluated on
// every sample, with the ego's arcs from the bicycle model instead of the closed form, over
// random scenes of static points and moving discs. In half of the scenes the controller asks for
// another steering than the measured one: the TTC is then the lower of the two arcs'. Checks the
// conservative advancement (samples skipped for far objects) and the pruning of the second arc
// by the first change nothing.
TEST(Aeb, RandomScenesMatchABruteForceSearch) {
  const AebOptions options;
  VehicleOptions no_lag;
  no_lag.speed_time_constant = 0.0;
  no_lag.steering_time_constant = 0.0;
  const BicycleModel model = *BicycleModel::create(no_lag);
  std::mt19937 random(12345);
  const auto uniform = [&](double low, double high) {
    return std::uniform_real_distribution<double>(low, high)(random);
  };
  const int count = static_cast<int>(std::ceil(options.horizon_s / options.step_s));
  int threats = 0, second_arc_lower = 0, braking_cannot_help = 0;
  for (int scene = 0; scene < 200; ++scene) {
    const VehicleState start = ego(0, 0, uniform(-kPi, kPi), uniform(0.0, 1.0), uniform(-0.5, 0.5));
    const double commanded_steering = scene % 2 == 0 ? start.steering : uniform(-0.5, 0.5);
    std::vector<Eigen::Vector2d> points;
    for (int i = 0; i < 20; ++i) points.emplace_back(uniform(-1.5, 1.5), uniform(-1.5, 1.5));
    std::vector<TrackedObstacle> obstacles;
    for (int i = 0; i < 5; ++i) {
      obstacles.push_back(obstacle(uniform(-1.5, 1.5), uniform(-1.5, 1.5), uniform(-0.8, 0.8),
                                   uniform(-0.8, 0.8), uniform(0.02, 0.2)));
    }
    // Stamped 0.3 s ago (old enough to mask no point, young enough to be extrapolated): their
    // positions then.
    AebInputs in = inputs_for(start);
    in.command.steering = commanded_steering;
    in.now = from_seconds(1.0);
    in.obstacles_stamp = from_seconds(0.7);
    std::vector<TrackedObstacle> stamped = obstacles;
    for (TrackedObstacle& o : stamped) o.position -= o.velocity * 0.3;
    in.scan_points = points;
    in.obstacles = stamped;

    // The first threat along the arc of a constant `steering`, sample by sample.
    const auto along = [&](double steering) {
      std::vector<double> times(count + 1);
      std::vector<OrientedBox> bodies(count + 1);
      VehicleState state = start;
      state.steering = steering;
      VehicleCommand hold;
      hold.speed = start.speed;
      hold.steering = steering;
      for (int k = 0; k <= count; ++k) {
        times[k] = std::min(options.horizon_s, k * options.step_s);
        if (k > 0) state = *model.step(state, hold, times[k] - times[k - 1]);
        bodies[k] = footprint_at(state.pose, no_lag);
      }
      const auto first = [&](const auto& clearance) {
        const double now = clearance(0);
        for (int k = 1; k <= count; ++k) {
          const double c = clearance(k);
          if (c < options.margin && c < now - 1e-9) {
            const double previous = clearance(k - 1);
            if (previous < options.margin) return times[k - 1];
            return times[k - 1] +
                   (times[k] - times[k - 1]) * (previous - options.margin) / (previous - c);
          }
        }
        return kInf;
      };
      double expected = kInf;
      for (const Eigen::Vector2d& p : points) {
        expected = std::min(expected, first([&](int k) { return signed_distance(bodies[k], p); }));
      }
      // An obstacle counts unless it reaches the ego at rest no more than a step later (braking
      // cannot help).
      const OrientedBox at_rest = footprint_at(start.pose, no_lag);
      for (const TrackedObstacle& o : obstacles) {
        const auto clearance_from = [&](const auto& body_at) {
          return [&, body_at](int k) {
            return signed_distance(body_at(k),
                                   Eigen::Vector2d(o.position + o.velocity * times[k])) -
                   o.radius;
          };
        };
        const double moving = first(clearance_from([&](int k) { return bodies[k]; }));
        const double resting = first(clearance_from([&](int) { return at_rest; }));
        if (resting > moving + options.step_s) {
          expected = std::min(expected, moving);
        } else if (std::isfinite(moving)) {
          ++braking_cannot_help;
        }
      }
      return expected;
    };
    const double measured_arc = along(start.steering);
    const double commanded_arc = along(commanded_steering);
    const double expected = std::min(measured_arc, commanded_arc);
    second_arc_lower += commanded_arc < measured_arc;
    const TimeToCollision got = time_to_collision(in, no_lag, options);
    if (std::isinf(expected)) {
      EXPECT_TRUE(std::isinf(got.ttc)) << scene << " " << got.ttc;
    } else {
      EXPECT_NEAR(got.ttc, expected, 1e-6) << scene;
      ++threats;
    }
  }
  EXPECT_GT(threats, 40);  // the scenes are not all trivially clear
  EXPECT_LT(threats, 190);
  EXPECT_GT(second_arc_lower, 10);     // and the commanded arc often decides
  EXPECT_GT(braking_cannot_help, 10);  // and obstacles that braking cannot escape are common
}

// The reviewer's probe: at rest, wheels straight, a scan point 15 cm ahead of the front and 9 cm
// right, the controller asking for 0.3 m/s at full left. The measured (straight) arc hits the
// point, the commanded one clears it (it passes 5 cm farther than the body's far corner reaches).
// Before, the AEB braked in every cycle for good: the prediction stayed on the straight arc and the
// steering was held straight. Now the wheels turn at rest while it brakes, the arcs meet, it
// releases and the robot drives its circle around the point.
TEST(Aeb, StoppedRobotTurnsItsWheelsAndDrivesOffAlongTheCommand) {
  const BicycleModel model = *BicycleModel::create(VehicleOptions{});
  EmergencyBrake aeb = brake();
  const std::vector<Eigen::Vector2d> point = {{kFront + 0.15, -0.09}};
  VehicleState state = ego(0, 0, 0, 0.0);
  VehicleCommand controller;
  controller.speed = 0.3;
  controller.steering = 0.5;
  int braking_cycles = 0, engagements = 0, last_braking_cycle = -1;
  double min_clearance = kInf, travelled = 0.0;
  for (int cycle = 0; cycle < 500; ++cycle) {  // 10 s
    AebInputs in;
    in.now = cycle * kCycle;
    in.ego = state;
    in.command = controller;
    in.scan_points = point;
    const AebDecision d = aeb.update(in);
    if (d.braking) {
      ++braking_cycles;
      last_braking_cycle = cycle;
      // Stopped: the commanded steering goes through, the speed does not.
      EXPECT_EQ(d.command.steering, 0.5) << cycle;
      EXPECT_TRUE(d.command.emergency_stop);
    }
    engagements += d.engaged;
    const VehicleState next = *model.step(state, d.command, to_seconds(kCycle));
    travelled += (next.pose.position - state.pose.position).norm();
    state = next;
    min_clearance =
        std::min(min_clearance, signed_distance(footprint_at(state.pose, {}), point[0]));
  }
  std::printf("braking %d cycles (last %d), travelled %.3f m, min clearance %.4f m\n",
              braking_cycles, last_braking_cycle, travelled, min_clearance);
  // Brakes at once (TTC (0.15 - 0.03) / 0.3 = 0.4 s on the straight arc); the wheels turning at
  // 3 rad/s clear the measured arc off the point within a few cycles, then min_hold_s = 0.5 s
  // (25 cycles) of clear way: released after 28 cycles (measured).
  EXPECT_EQ(engagements, 1);
  EXPECT_GT(braking_cycles, 25);
  EXPECT_LE(braking_cycles, 35);
  EXPECT_EQ(last_braking_cycle, braking_cycles - 1);  // one stretch, from the first cycle
  EXPECT_GT(travelled, 2.5);                          // ~9 s at 0.3 m/s
  EXPECT_GT(min_clearance, kMargin);                  // never inside the margin of the point
}

TEST(Aeb, PredictsAlongTheLowerOfTheMeasuredAndCommandedArcs) {
  // Full left: R = 0.275 m; a point on that circle is on the commanded arc only.
  const std::vector<Eigen::Vector2d> on_arc = {{0.275, 0.275}};
  AebInputs in = inputs_for(ego(0, 0, 0, 0.5));
  in.scan_points = on_arc;
  EXPECT_TRUE(std::isinf(ttc(in).ttc));
  in.command.steering = 0.5;
  const double turning = ttc(in).ttc;
  EXPECT_LT(turning, 0.5);
  // And the other way round: wheels at full left, command straight, the same TTC.
  AebInputs swapped = inputs_for(ego(0, 0, 0, 0.5, 0.5));
  swapped.scan_points = on_arc;
  swapped.command.steering = 0.0;
  EXPECT_EQ(ttc(swapped).ttc, turning);
  // A steering command beyond delta_max is clamped, a non-finite one leaves the measured arc.
  in.command.steering = 3.0;
  EXPECT_EQ(ttc(in).ttc, turning);
  in.command.steering = kNaN;
  EXPECT_TRUE(std::isinf(ttc(in).ttc));
}

TEST(Aeb, WhileBrakingTheSteeringIsHeldWhileMovingAndCommandedOnceStopped) {
  EmergencyBrake aeb = brake();
  const std::vector<Eigen::Vector2d> wall_ahead = wall({kFront + 0.1, -0.5}, {kFront + 0.1, 0.5});
  AebInputs in = inputs_for(ego(0, 0, 0, 0.5, 0.1));
  in.command.steering = -0.3;
  in.scan_points = wall_ahead;
  AebDecision d = aeb.update(in);
  ASSERT_TRUE(d.braking);
  EXPECT_EQ(d.command.steering, 0.1);  // moving: stops on the measured arc
  in.ego.speed = 0.03;                 // still above stopped_speed
  EXPECT_EQ(aeb.update(in).command.steering, 0.1);
  in.ego.speed = 0.02;  // stopped
  EXPECT_EQ(aeb.update(in).command.steering, -0.3);
  in.command.steering = -2.0;  // clamped
  EXPECT_EQ(aeb.update(in).command.steering, -0.5);
  in.command.steering = kNaN;  // held
  EXPECT_EQ(aeb.update(in).command.steering, 0.1);
}

// Closed loop: the controller drives the robot at 0.3 m/s along a straight reference at a post
// 9 cm right of its centre line; the AEB stops it. Then the planner replans from the stopped
// robot: a trajectory that turns left around the post. The robot drives off along it.
TEST(Aeb, ClosedLoopDrivesOffWhenTheReferenceTurnsAwayAfterTheStop) {
  QuinticPiece piece;
  piece.duration = 10.0;
  piece.coefficients(0, 1) = 0.3;
  PlannedTrajectory reference;
  reference.pieces = {piece};
  // A post of 2 cm radius whose nearest point is 9 cm right of the centre line.
  std::vector<Eigen::Vector2d> post;
  const Eigen::Vector2d post_centre(1.2, -0.11);
  for (int i = 0; i < 12; ++i) {
    const double a = 2.0 * kPi * i / 12.0;
    post.push_back(post_centre + 0.02 * Eigen::Vector2d(std::cos(a), std::sin(a)));
  }
  const BicycleModel model = *BicycleModel::create(VehicleOptions{});
  TrackingController controller = *TrackingController::create(VehicleOptions{});
  EmergencyBrake aeb = brake();
  VehicleState state = ego(0, 0, 0, 0.3);
  int engagements = 0, releases = 0;
  bool was_braking = false, replanned = false;
  double min_clearance = kInf;
  TimeNs stopped_at = -1, released_at = -1;
  const TimeNs replan_at = from_seconds(5.0);
  Eigen::Vector2d goal = Eigen::Vector2d::Zero();
  for (TimeNs t = 0; t <= from_seconds(12.0); t += kCycle) {
    if (t == replan_at) {
      // From the stopped robot: a quarter circle of 0.4 m radius to the left at 0.3 m/s, then
      // 0.4 m straight, ending at rest (a MINCO, as JSTP sends). It starts at speed, so the
      // controller asks at once for 0.3 m/s and a left turn: with the measured (straight) arc at
      // that speed the AEB would hold the robot for good.
      ASSERT_TRUE(aeb.braking());
      const double h = state.pose.heading;
      const Eigen::Vector2d forward(std::cos(h), std::sin(h));
      const Eigen::Vector2d left(-forward.y(), forward.x());
      const Eigen::Vector2d centre = state.pose.position + 0.4 * left;
      const auto on_circle = [&](double angle) {
        return Eigen::Vector2d(centre - 0.4 * std::cos(angle) * left +
                               0.4 * std::sin(angle) * forward);
      };
      react::trajectory::BoundaryState head = react::trajectory::BoundaryState::Zero();
      head.col(0) = state.pose.position;
      head.col(1) = 0.3 * forward;
      head.col(2) = 0.3 * 0.3 / 0.4 * left;
      react::trajectory::BoundaryState tail = react::trajectory::BoundaryState::Zero();
      goal = on_circle(kPi / 2.0) + 0.4 * left;
      tail.col(0) = goal;
      Eigen::Matrix2Xd q(2, 3);
      q.col(0) = on_circle(kPi / 6.0);
      q.col(1) = on_circle(kPi / 3.0);
      q.col(2) = on_circle(kPi / 2.0);
      Eigen::VectorXd durations(4);
      durations << 0.7, 0.7, 0.7, 2.0;
      react::trajectory::MincoS3 minco;
      ASSERT_TRUE(minco.reset(head, tail, 4).ok());
      ASSERT_TRUE(minco.generate(q, durations).ok());
      reference = PlannedTrajectory{};
      reference.start_time = t;
      reference.pieces = minco.to_pieces();
      controller.reset();
      replanned = true;
    }
    AebInputs in;
    in.now = t;
    in.ego = state;
    in.command = controller.update(state, reference, t).command;
    in.scan_points = post;
    const AebDecision d = aeb.update(in);
    engagements += d.braking && !was_braking;
    if (!d.braking && was_braking) {
      ++releases;
      released_at = t;
    }
    was_braking = d.braking;
    state = *model.step(state, d.command, to_seconds(kCycle));
    if (d.braking && state.speed == 0.0 && stopped_at < 0) stopped_at = t;
    for (const Eigen::Vector2d& p : post) {
      min_clearance = std::min(min_clearance, signed_distance(footprint_at(state.pose, {}), p));
    }
  }
  ASSERT_TRUE(replanned);
  std::printf("stopped at %.2f s, released at %.2f s, min clearance %.4f m, %.4f m from the goal\n",
              to_seconds(stopped_at), to_seconds(released_at), min_clearance,
              (state.pose.position - goal).norm());
  EXPECT_EQ(engagements, 1);
  EXPECT_EQ(releases, 1);
  EXPECT_GT(stopped_at, 0);
  EXPECT_LT(stopped_at, replan_at);
  // Released within 1 s of the replan (the wheels turn at rest, then min_hold_s; measured
  // 0.56 s), and the robot ends where the new reference does (measured 1 cm).
  EXPECT_GT(released_at, replan_at);
  EXPECT_LT(released_at, replan_at + from_seconds(1.0));
  EXPECT_LT((state.pose.position - goal).norm(), 0.02);
  EXPECT_GT(min_clearance, kMargin);
}

// A robot last heard from while turning: extrapolated without limit it circles for ever and
// crosses the (resting) ego's body every lap, a false alarm each time. Stale, it is static at its
// last pose, next to the ego but not coming at it.
TEST(Aeb, StaleRobotStatesAreStaticAtTheirLastPose) {
  std::vector<RobotState> others = {robot(2, 0.4, -0.3, kPi / 2.0, 0.5)};
  others[0].steering = 0.5;  // circle of 0.275 m through the ego's body
  // The ego about to drive off, wheels turned left, away from the robot's last pose (at rest
  // for good it could not brake for anything: see Aeb.ObjectsThatBrakingCannotEscapeAreNoThreat).
  AebInputs in = inputs_for(ego(0, 0, 0, 0.0, 0.5));
  in.command.speed = 0.3;
  in.robots = others;
  AebOptions unlimited;
  unlimited.max_state_age_s = 1e9;  // the old behaviour
  int alarms = 0, alarms_unlimited = 0;
  for (int age_ds = 10; age_ds <= 600; ++age_ds) {  // 1 s to 60 s
    in.now = from_seconds(0.1 * age_ds);
    const TimeToCollision t = ttc(in);
    EXPECT_EQ(t.stale, 1u);
    alarms += t.ttc < AebOptions{}.brake_ttc_s;
    alarms_unlimited += time_to_collision(in, {}, unlimited).ttc < AebOptions{}.brake_ttc_s;
  }
  std::printf("false alarms over 1..60 s of age: %d, extrapolated without limit %d of 591\n",
              alarms, alarms_unlimited);
  EXPECT_EQ(alarms, 0);
  EXPECT_GT(alarms_unlimited, 50);
  // Fresh (0.4 s old), it is still predicted along its arc: it comes at the ego, which at rest
  // for good cannot brake for it (a threat left out: braking cannot help).
  in = inputs_for(ego(0, 0, 0, 0.0));
  in.now = from_seconds(0.4);
  in.robots = others;
  EXPECT_EQ(ttc(in).stale, 0u);
  EXPECT_TRUE(std::isinf(ttc(in).ttc));
  EXPECT_TRUE(ttc(in).braking_cannot_help);
  // A stamp in the future by more than max_state_age_s is stale too, and so is one so far off
  // that now - stamp overflows int64.
  in.now = 0;
  others[0].stamp = from_seconds(0.6);
  EXPECT_EQ(ttc(in).stale, 1u);
  in.now = from_seconds(1.7e9);
  others[0].stamp = std::numeric_limits<TimeNs>::min();
  EXPECT_EQ(ttc(in).stale, 1u);
  EXPECT_TRUE(std::isinf(ttc(in).ttc));
}

TEST(Aeb, StaleRobotIsStillAThreatWhenTheEgoDrivesAtIt) {
  // Its rear 0.3 m ahead of the ego's front, last seen 5 s ago driving away in a turn.
  std::vector<RobotState> others = {robot(2, kFront + 0.3 + 0.035, 0.0, 0.0, 0.5)};
  others[0].steering = 0.3;
  AebInputs in = inputs_for(ego(0, 0, 0, 0.5));
  in.now = from_seconds(5.0);
  in.robots = others;
  const TimeToCollision t = ttc(in);
  EXPECT_NEAR(t.ttc, (0.3 - kMargin) / 0.5, 1e-9);
  EXPECT_EQ(t.kind, ThreatKind::kRobot);
  EXPECT_EQ(t.stale, 1u);
}

// Obstacles whose stamp was never set (0) on system time, or is old: static at their reported
// positions and counted, not pushed away along their velocity (and lost).
TEST(Aeb, StaleOrMissingObstacleStampsAreStaticAndCounted) {
  // A disc of 0.1 m whose edge is 0.3 m ahead of the front, crossing at 0.5 m/s.
  const std::vector<TrackedObstacle> obstacles = {obstacle(kFront + 0.3 + 0.1, 0.0, 0.0, 0.5, 0.1)};
  AebInputs in = inputs_for(ego(0, 0, 0, 0.5));
  in.obstacles = obstacles;
  for (const TimeNs now : {from_seconds(1.7e9), from_seconds(12.0)}) {
    in.now = now;
    in.obstacles_stamp = 0;  // unset on system time; 12 s old in the second case
    const TimeToCollision t = ttc(in);
    EXPECT_NEAR(t.ttc, (0.3 - kMargin) / 0.5, 1e-9) << now;
    EXPECT_EQ(t.kind, ThreatKind::kObstacle);
    EXPECT_EQ(t.stale, 1u);
    EXPECT_EQ(t.ignored, 0u);
  }
  // Fresh (0.5 s old at most): extrapolated, it has crossed 0.25 m and is no threat.
  in.now = from_seconds(12.0);
  in.obstacles_stamp = in.now - from_seconds(0.5);
  EXPECT_TRUE(std::isinf(ttc(in).ttc));
  EXPECT_EQ(ttc(in).stale, 0u);
  // Stale obstacles mask no scan points: a point 1 cm in front of the disc (within mask_margin)
  // is masked while the stamp is fresh, a threat of its own once it is not.
  const std::vector<Eigen::Vector2d> its_points = {{kFront + 0.29, 0.0}};
  const std::vector<TrackedObstacle> resting = {obstacle(kFront + 0.3 + 0.1, 0.0, 0.0, 0.0, 0.1)};
  in.obstacles = resting;
  in.scan_points = its_points;
  in.obstacles_stamp = in.now;
  EXPECT_EQ(ttc(in).kind, ThreatKind::kObstacle);
  in.obstacles_stamp = 0;
  EXPECT_EQ(ttc(in).kind, ThreatKind::kScanPoint);
  EXPECT_NEAR(ttc(in).ttc, (0.29 - kMargin) / 0.5, 1e-9);
}

// Finite but absurd obstacle velocities (1e200 makes the clearances and closing speeds infinite,
// the advancement's sample index NaN, and its cast to int undefined) are ignored and counted.
TEST(Aeb, NonPhysicalObstacleSpeedsAreIgnored) {
  const std::vector<Eigen::Vector2d> points = {{kFront + 0.2, 0.0}};
  const std::vector<TrackedObstacle> obstacles = {
      obstacle(kFront + 0.5, 0.0, -1e200, 0.0, 0.1), obstacle(kFront + 0.5, 0.0, 1e300, 1e300, 0.1),
      obstacle(kFront + 0.5, 0.0, 0.0, -150.0, 0.1), obstacle(5.0, 5.0, 99.0, 0.0, 0.1)};
  AebInputs in = inputs_for(ego(0, 0, 0, 0.5));
  in.scan_points = points;
  in.obstacles = obstacles;
  in.obstacles_stamp = in.now;
  const TimeToCollision t = ttc(in);
  EXPECT_EQ(t.ignored, 3u);  // 99 m/s is allowed
  EXPECT_NEAR(t.ttc, (0.2 - kMargin) / 0.5, 1e-9);
  EXPECT_EQ(t.kind, ThreatKind::kScanPoint);
}

TEST(Aeb, BadInput) {
  // A non-finite own state brakes.
  EmergencyBrake aeb = brake();
  AebInputs in = inputs_for(ego(kNaN, 0, 0, 0.5));
  AebDecision d = aeb.update(in);
  EXPECT_EQ(d.ttc.kind, ThreatKind::kInvalidInput);
  EXPECT_EQ(d.ttc.ttc, 0.0);
  EXPECT_TRUE(d.braking);
  EXPECT_TRUE(std::isfinite(d.command.steering));
  // Non-finite objects are skipped and counted; the valid ones still count.
  const std::vector<Eigen::Vector2d> points = {{kNaN, 0.0}, {kFront + 0.2, 0.0}};
  const std::vector<TrackedObstacle> obstacles = {obstacle(1.0, kNaN, 0, 0, 0.1),
                                                  obstacle(1.0, 0.0, 0, 0, -0.1)};
  std::vector<RobotState> robots = {robot(2, 1.0, 0.0, kPi, 0.5)};
  robots[0].steering = kNaN;
  in = inputs_for(ego(0, 0, 0, 0.5));
  in.scan_points = points;
  in.obstacles = obstacles;
  in.robots = robots;
  const TimeToCollision t = ttc(in);
  EXPECT_EQ(t.ignored, 4u);
  EXPECT_NEAR(t.ttc, (0.2 - kMargin) / 0.5, 1e-9);
  // The robot's own state among the others is skipped by id.
  const std::vector<RobotState> with_self = {robot(7, 0.5, 0.0, kPi, 0.5)};
  in = inputs_for(ego(0, 0, 0, 0.5));
  in.robots = with_self;
  EXPECT_LT(ttc(in).ttc, 0.5);
  in.self_id = 7;
  EXPECT_TRUE(std::isinf(ttc(in).ttc));
}

TEST(Aeb, RejectsBadOptions) {
  AebOptions o;
  EXPECT_TRUE(validate(o).ok());
  o.release_ttc_s = 0.4;  // under brake_ttc_s
  EXPECT_FALSE(validate(o).ok());
  EXPECT_FALSE(EmergencyBrake::create(VehicleOptions{}, o).ok());
  o = AebOptions{};
  o.horizon_s = 0.7;  // under release_ttc_s
  EXPECT_FALSE(validate(o).ok());
  o = AebOptions{};
  o.step_s = 1e-4;  // too many samples
  EXPECT_FALSE(validate(o).ok());
  o = AebOptions{};
  o.max_state_age_s = 0.1;  // under max_mask_age_s
  EXPECT_FALSE(validate(o).ok());
  o = AebOptions{};
  o.stopped_speed = -0.01;
  EXPECT_FALSE(validate(o).ok());
  o = AebOptions{};
  o.margin = kNaN;
  EXPECT_FALSE(validate(o).ok());
  // time_to_collision refuses to guess with invalid options: TTC 0.
  EXPECT_EQ(time_to_collision(inputs_for(ego(0, 0, 0, 0)), {}, o).kind, ThreatKind::kInvalidInput);
}

}  // namespace
}  // namespace react::vehicle
