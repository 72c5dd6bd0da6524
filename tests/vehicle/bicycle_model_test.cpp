#include "react/vehicle/bicycle_model.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

namespace react::vehicle {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

BicycleModel model(const VehicleOptions& vehicle = {}, const IntegrationOptions& integration = {}) {
  auto created = BicycleModel::create(vehicle, integration);
  EXPECT_TRUE(created.ok());
  return *created;
}

VehicleCommand command(double speed, double steering) {
  VehicleCommand c;
  c.speed = speed;
  c.steering = steering;
  return c;
}

// Steps `state` n times by dt with `c` held.
VehicleState run(const BicycleModel& m, VehicleState state, const VehicleCommand& c, double dt,
                 int n) {
  for (int i = 0; i < n; ++i) state = *m.step(state, c, dt);
  return state;
}

TEST(BicycleModel, RespectsEveryLimitAtEveryStep) {
  const VehicleOptions o;  // v 1.0, a 2.0, delta 0.5, rate 3.0
  const BicycleModel m = model(o);
  const double dt = 0.01;
  // Commands far beyond the limits, switching sign every 0.7 s.
  VehicleState state;
  double max_speed = 0.0, max_accel = 0.0, max_delta = 0.0, max_rate = 0.0;
  for (int i = 0; i < 400; ++i) {
    const double sign = (i / 70) % 2 == 0 ? 1.0 : -1.0;
    const VehicleState next = *m.step(state, command(5.0 * sign, 2.0 * sign), dt);
    max_speed = std::max(max_speed, std::abs(next.speed));
    max_delta = std::max(max_delta, std::abs(next.steering));
    max_accel = std::max(max_accel, std::abs(next.speed - state.speed) / dt);
    max_rate = std::max(max_rate, std::abs(next.steering - state.steering) / dt);
    EXPECT_LE(std::abs(next.acceleration), o.max_acceleration + 1e-12);
    state = next;
  }
  // Approached (the lag makes it asymptotic), never exceeded.
  EXPECT_LE(max_speed, o.max_speed);
  EXPECT_GT(max_speed, 0.98 * o.max_speed);
  EXPECT_LE(max_delta, o.max_steering_angle);
  EXPECT_GT(max_delta, 0.99 * o.max_steering_angle);
  EXPECT_LE(max_accel, o.max_acceleration + 1e-9);
  EXPECT_GT(max_accel, 0.99 * o.max_acceleration);
  EXPECT_LE(max_rate, o.max_steering_rate + 1e-9);
  EXPECT_GT(max_rate, 0.99 * o.max_steering_rate);
}

TEST(BicycleModel, ClampsAMeasuredStateOutsideTheLimits) {
  const VehicleOptions o;
  VehicleState state;
  state.speed = 3.0;
  state.steering = -1.0;
  const VehicleState next = *model(o).step(state, command(1.0, -0.5), 1e-6);
  EXPECT_NEAR(next.speed, 1.0, 1e-9);
  EXPECT_NEAR(next.steering, -0.5, 1e-9);
}

TEST(BicycleModel, SmallStepsFollowTheFirstOrderLag) {
  // 0.1 m/s in tau_v = 0.1 s needs 1 m/s^2 < a_max and 0.1 rad in tau_delta = 0.05 s needs
  // 2 rad/s < 3 rad/s: no limit binds, pure exponentials.
  const VehicleOptions o;
  const BicycleModel m = model(o);
  for (const double t : {0.05, 0.1, 0.3}) {
    const int n = static_cast<int>(std::lround(t / 0.01));
    const VehicleState s = run(m, VehicleState{}, command(0.1, 0.1), 0.01, n);
    EXPECT_NEAR(s.speed, 0.1 * (1.0 - std::exp(-t / 0.1)), 1e-12) << t;
    EXPECT_NEAR(s.steering, 0.1 * (1.0 - std::exp(-t / 0.05)), 1e-12) << t;
    EXPECT_NEAR(s.acceleration, 0.1 / 0.1 * std::exp(-t / 0.1), 1e-12) << t;
  }
  // One time constant: 63.2 % of the step.
  const VehicleState at_tau = run(m, VehicleState{}, command(0.1, 0.0), 0.1, 1);
  EXPECT_NEAR(at_tau.speed / 0.1, 1.0 - std::exp(-1.0), 1e-12);
}

TEST(BicycleModel, LargeStepsRampAtTheLimitThenLag) {
  // 0 -> 1 m/s: the lag asks for 10 m/s^2, so v ramps at a_max = 2 until the remaining error is
  // a_max tau_v = 0.2 m/s (t = 0.4 s), then decays exponentially.
  const VehicleOptions o;
  const BicycleModel m = model(o);
  const VehicleState at_ramp = run(m, VehicleState{}, command(1.0, 0.0), 0.01, 20);
  EXPECT_NEAR(at_ramp.speed, 0.4, 1e-12);
  EXPECT_NEAR(at_ramp.acceleration, 2.0, 1e-12);
  const VehicleState s = run(m, VehicleState{}, command(1.0, 0.0), 0.01, 50);
  EXPECT_NEAR(s.speed, 1.0 - 0.2 * std::exp(-1.0), 1e-12);
  // Steering 0 -> 0.5: ramp at 3 rad/s until 0.5 - 3 * 0.05 = 0.35 rad (t = 0.35 / 3 s).
  const VehicleState d = run(m, VehicleState{}, command(0.0, 0.5), 0.01, 20);
  EXPECT_NEAR(d.steering, 0.5 - 0.15 * std::exp(-(0.2 - 0.35 / 3.0) / 0.05), 1e-12);
}

TEST(BicycleModel, TheLagIsExactWhateverTheStep) {
  const BicycleModel m = model();
  const VehicleState one = run(m, VehicleState{}, command(0.8, -0.4), 0.5, 1);
  const VehicleState many = run(m, VehicleState{}, command(0.8, -0.4), 0.001, 500);
  EXPECT_NEAR(one.speed, many.speed, 1e-12);
  EXPECT_NEAR(one.steering, many.steering, 1e-12);
}

TEST(BicycleModel, ZeroTimeConstantsAreRateLimitersOnly) {
  VehicleOptions o;
  o.speed_time_constant = 0.0;
  o.steering_time_constant = 0.0;
  const BicycleModel m = model(o);
  const VehicleState half = run(m, VehicleState{}, command(0.6, 0.3), 0.05, 3);  // 0.15 s
  EXPECT_NEAR(half.speed, 0.3, 1e-12);                                           // 2 * 0.15
  EXPECT_NEAR(half.steering, 0.3, 1e-12);  // reached after 0.1 s, then held
  const VehicleState full = run(m, VehicleState{}, command(0.6, 0.3), 0.05, 8);
  EXPECT_NEAR(full.speed, 0.6, 1e-12);
  EXPECT_EQ(full.acceleration, 0.0);
}

TEST(BicycleModel, EmergencyStopDeceleratesAtTheLimitWithoutLagAndDoesNotReverse) {
  const VehicleOptions o;
  const BicycleModel m = model(o);
  VehicleState moving;
  moving.speed = 1.0;
  VehicleCommand stop = command(1.0, 0.0);  // the speed is ignored
  stop.emergency_stop = true;
  EXPECT_NEAR(run(m, moving, stop, 0.05, 5).speed, 0.5, 1e-12);
  const VehicleState stopped = run(m, moving, stop, 0.05, 20);
  EXPECT_EQ(stopped.speed, 0.0);
  // Travelled v^2 / (2 a_max) = 0.25 m.
  EXPECT_NEAR(stopped.pose.position.x(), 0.25, 1e-9);
}

TEST(BicycleModel, DrivesACircleOfRadiusLOverTanDelta) {
  VehicleState state;
  state.speed = 0.5;
  state.steering = 0.3;
  const BicycleModel m = model();
  const double radius = 0.15 / std::tan(0.3);
  const double period = 2.0 * kPi * radius / 0.5;
  const int n = 1000;
  VehicleState s = state;
  for (int i = 1; i <= n; ++i) {
    s = *m.step(s, command(0.5, 0.3), period / n);
    const double phi = 0.5 * i * (period / n) / radius;
    EXPECT_NEAR(s.pose.position.x(), radius * std::sin(phi), 1e-10);
    EXPECT_NEAR(s.pose.position.y(), radius * (1.0 - std::cos(phi)), 1e-10);
  }
  EXPECT_NEAR(s.pose.position.norm(), 0.0, 1e-10);
  EXPECT_NEAR(std::remainder(s.pose.heading, 2.0 * kPi), 0.0, 1e-10);
}

// The pose error after 1 s against a 0.1 ms reference, with one RK4 step per model step.
double pose_error(double dt) {
  VehicleState start;
  start.speed = 0.2;
  IntegrationOptions coarse;
  coarse.max_substep_s = 1.0;  // no sub-stepping: one RK4 step per call (plus ramp ends)
  const BicycleModel m = model(VehicleOptions{}, coarse);
  // Both actuators ramp first (the commands saturate the lag), then decay.
  const VehicleCommand c = command(0.8, 0.45);
  const int n = static_cast<int>(std::lround(1.0 / dt));
  const VehicleState s = run(m, start, c, dt, n);
  const VehicleState reference = run(m, start, c, 1e-4, 10000);
  return (s.pose.position - reference.pose.position).norm() +
         std::abs(s.pose.heading - reference.pose.heading);
}

TEST(BicycleModel, IntegrationConvergesWithFourthOrder) {
  const double e1 = pose_error(0.1);
  const double e2 = pose_error(0.05);
  const double e3 = pose_error(0.025);
  std::printf("pose error after 1 s: %.3g (dt 0.1), %.3g (0.05), %.3g (0.025)\n", e1, e2, e3);
  EXPECT_LT(e1, 1e-4);
  // Halving the step divides the error by about 2^4 = 16.
  EXPECT_GT(e1 / e2, 12.0) << e1 << " " << e2;
  EXPECT_GT(e2 / e3, 12.0) << e2 << " " << e3;
}

TEST(BicycleModel, SubStepsMakeLongStepsAccurate) {
  const BicycleModel m = model();  // 5 ms sub-steps
  VehicleState start;
  start.speed = 0.5;
  const VehicleState one = run(m, start, command(0.5, 0.4), 1.0, 1);
  const VehicleState fine = run(m, start, command(0.5, 0.4), 1e-3, 1000);
  EXPECT_NEAR((one.pose.position - fine.pose.position).norm(), 0.0, 1e-9);
}

TEST(BicycleModel, NonFiniteCommandsStopAndHoldTheSteering) {
  const BicycleModel m = model();
  VehicleState moving;
  moving.speed = 0.5;
  moving.steering = 0.2;
  const VehicleState s = run(m, moving, command(kNaN, kNaN), 0.02, 100);
  EXPECT_NEAR(s.speed, 0.0, 1e-6);
  EXPECT_NEAR(s.steering, 0.2, 1e-12);
  EXPECT_TRUE(s.pose.position.allFinite());
  const VehicleState inf = *m.step(moving, command(kInf, -kInf), 0.02);
  EXPECT_LT(inf.speed, 0.5);
  EXPECT_EQ(inf.steering, 0.2);
}

TEST(BicycleModel, RejectsBadStepsStatesAndOptions) {
  const BicycleModel m = model();
  EXPECT_FALSE(m.step(VehicleState{}, command(0, 0), 0.0).ok());
  EXPECT_FALSE(m.step(VehicleState{}, command(0, 0), -0.01).ok());
  EXPECT_FALSE(m.step(VehicleState{}, command(0, 0), kNaN).ok());
  EXPECT_FALSE(m.step(VehicleState{}, command(0, 0), 11.0).ok());
  VehicleState broken;
  broken.pose.heading = kNaN;
  EXPECT_FALSE(m.step(broken, command(0, 0), 0.01).ok());
  VehicleOptions bad;
  bad.wheelbase = -1.0;
  EXPECT_FALSE(BicycleModel::create(bad).ok());
  IntegrationOptions bad_integration;
  bad_integration.max_substep_s = 0.0;
  EXPECT_FALSE(BicycleModel::create(VehicleOptions{}, bad_integration).ok());
}

// A tiny max_substep_s would make ceil(dt / max_substep_s) overflow int (1e-12 and a 10 s step:
// 1e13 sub-intervals, undefined behaviour in the cast). It is refused below 1 us, which still
// bounds a step at 1e7 sub-intervals.
TEST(BicycleModel, RefusesSubstepsUnderAMicrosecond) {
  IntegrationOptions integration;
  for (const double tiny : {1e-12, 9.9e-7, -1e-3}) {
    integration.max_substep_s = tiny;
    const auto refused = BicycleModel::create(VehicleOptions{}, integration);
    ASSERT_FALSE(refused.ok()) << tiny;
    EXPECT_NE(refused.error().message.find("max_substep_s"), std::string::npos);
  }
  integration.max_substep_s = IntegrationOptions::kMinSubstep;
  const BicycleModel fine = model(VehicleOptions{}, integration);
  VehicleState state;
  state.speed = 0.5;
  const VehicleState a = *fine.step(state, command(0.8, 0.3), 0.02);  // 20000 sub-intervals
  const VehicleState b = *model().step(state, command(0.8, 0.3), 0.02);
  EXPECT_NEAR((a.pose.position - b.pose.position).norm(), 0.0, 1e-10);  // rounding only
}

TEST(BicycleModel, ConvertsRobotStates) {
  RobotState robot;
  robot.robot_id = 3;
  robot.stamp = 42;
  robot.pose.position = {1.0, 2.0};
  robot.pose.heading = 0.5;
  robot.speed = 0.4;
  robot.steering = -0.1;
  robot.acceleration = 0.2;
  const VehicleState state = from_robot_state(robot);
  RobotState back;
  back.robot_id = 3;
  back.stamp = 42;
  assign_to(state, back);
  EXPECT_EQ(back, robot);
}

}  // namespace
}  // namespace react::vehicle
