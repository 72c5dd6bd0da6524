#include "react/vehicle/flatness.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

#include "react/vehicle/bicycle_model.hpp"

namespace react::vehicle {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kL = 0.15;

// p(t) = centre + R (cos(w t + phase), sin(w t + phase)) and its derivatives; w < 0 is clockwise.
FlatOutputs circle(double radius, double w, double t, double phase = 0.0) {
  const double a = w * t + phase;
  const Eigen::Vector2d u(std::cos(a), std::sin(a));
  const Eigen::Vector2d n(-std::sin(a), std::cos(a));
  FlatOutputs out;
  out.position = radius * u;
  out.velocity = radius * w * n;
  out.acceleration = -radius * w * w * u;
  out.jerk = -radius * w * w * w * n;
  return out;
}

FlatState flat(const FlatOutputs& outputs, double fallback = 0.0) {
  auto state = flat_state(outputs, fallback);
  EXPECT_TRUE(state.ok());
  return *state;
}

TEST(Flatness, CircleGivesItsCurvatureAndSteering) {
  for (const double radius : {0.5, 1.0, 3.0}) {
    for (const double w : {0.8, -0.5}) {
      const FlatState s = flat(circle(radius, w, 0.7));
      const double sign = w > 0.0 ? 1.0 : -1.0;
      EXPECT_NEAR(s.speed, radius * std::abs(w), 1e-12);
      EXPECT_NEAR(s.curvature, sign / radius, 1e-12);
      EXPECT_NEAR(s.steering, std::atan(sign * kL / radius), 1e-12);
      EXPECT_NEAR(s.yaw_rate, w, 1e-12);
      EXPECT_NEAR(s.acceleration, 0.0, 1e-12);
      EXPECT_NEAR(s.curvature_rate, 0.0, 1e-12);
      EXPECT_NEAR(s.steering_rate, 0.0, 1e-12);
      EXPECT_NEAR(std::remainder(s.heading - (w * 0.7 + sign * kPi / 2.0), 2.0 * kPi), 0.0, 1e-12);
      EXPECT_TRUE(s.heading_defined);
    }
  }
}

// Flat outputs -> (v, delta) -> the bicycle model -> the same circle.
TEST(Flatness, CircleRoundTripThroughTheBicycleModel) {
  const double radius = 0.8;
  const double w = 0.5 / radius;                                 // 0.5 m/s
  const FlatState s = flat(circle(radius, w, 0.0, -kPi / 2.0));  // starts at (0, -R) heading +x
  VehicleOptions vehicle;
  vehicle.speed_time_constant = 0.0;
  vehicle.steering_time_constant = 0.0;
  const BicycleModel model = *BicycleModel::create(vehicle);
  VehicleState state;
  state.pose.position = s.position;
  state.pose.heading = s.heading;
  state.speed = s.speed;
  state.steering = s.steering;
  VehicleCommand command;
  command.speed = s.speed;
  command.steering = s.steering;
  for (int i = 1; i <= 500; ++i) {
    state = *model.step(state, command, 0.02);
    const FlatOutputs expected = circle(radius, w, 0.02 * i, -kPi / 2.0);
    ASSERT_NEAR((state.pose.position - expected.position).norm(), 0.0, 1e-9) << i;
  }
}

// Reversing (flatness.hpp, "Reversing"): with allow_reverse and a heading opposite to p', the
// same circle is driven backwards: signed speed and steering curvature, heading + pi, the same yaw
// rate; and the bicycle model driven with those commands stays on the circle.
TEST(Flatness, ReversingMirrorsSpeedHeadingAndSteering) {
  FlatnessOptions options;
  options.allow_reverse = true;
  const double radius = 0.8;
  const double w = 0.3 / radius;
  const FlatOutputs outputs = circle(radius, w, 0.0, -kPi / 2.0);  // at (0, -R), p' along +x
  const FlatState forward = *flat_state(outputs, 0.2, options);    // heading near p': forwards
  EXPECT_FALSE(forward.reverse);
  const FlatState back = *flat_state(outputs, kPi - 0.2, options);  // facing -x: backwards
  EXPECT_TRUE(back.reverse);
  EXPECT_NEAR(back.speed, -forward.speed, 1e-12);
  EXPECT_NEAR(std::remainder(back.heading - forward.heading - kPi, 2.0 * kPi), 0.0, 1e-12);
  EXPECT_NEAR(back.yaw_rate, forward.yaw_rate, 1e-12);
  EXPECT_NEAR(back.curvature, -forward.curvature, 1e-12);
  EXPECT_NEAR(back.steering, -forward.steering, 1e-12);
  EXPECT_NEAR(back.acceleration, -forward.acceleration, 1e-12);
  // Without allow_reverse the heading is never used: always forwards.
  EXPECT_FALSE(flat(outputs, kPi).reverse);
  EXPECT_NEAR(flat(outputs, kPi).speed, forward.speed, 1e-12);

  VehicleOptions vehicle;
  vehicle.speed_time_constant = 0.0;
  vehicle.steering_time_constant = 0.0;
  const BicycleModel model = *BicycleModel::create(vehicle);
  VehicleState state;
  state.pose.position = back.position;
  state.pose.heading = back.heading;
  state.speed = back.speed;
  state.steering = back.steering;
  VehicleCommand command;
  command.speed = back.speed;
  command.steering = back.steering;
  for (int i = 1; i <= 200; ++i) {
    state = *model.step(state, command, 0.02);
    const FlatOutputs expected = circle(radius, w, 0.02 * i, -kPi / 2.0);
    ASSERT_NEAR((state.pose.position - expected.position).norm(), 0.0, 1e-9) << i;
  }
}

TEST(Flatness, StraightLine) {
  FlatOutputs line;
  line.position = {1.0, 2.0};
  line.velocity = {0.3, 0.4};      // 0.5 m/s
  line.acceleration = {0.6, 0.8};  // 1 m/s^2 along the line
  const FlatState s = flat(line);
  EXPECT_NEAR(s.speed, 0.5, 1e-12);
  EXPECT_NEAR(s.heading, std::atan2(0.4, 0.3), 1e-12);
  EXPECT_NEAR(s.acceleration, 1.0, 1e-12);
  EXPECT_EQ(s.curvature, 0.0);
  EXPECT_EQ(s.steering, 0.0);
  EXPECT_EQ(s.steering_rate, 0.0);
  EXPECT_EQ(s.position, line.position);
  // Braking along the line: negative longitudinal acceleration, still no curvature.
  line.acceleration = -line.acceleration;
  EXPECT_NEAR(flat(line).acceleration, -1.0, 1e-12);
  EXPECT_EQ(flat(line).curvature, 0.0);
}

// A generic quintic piece: the rates match central differences of the angles.
PlannedTrajectory generic_piece() {
  QuinticPiece piece;
  piece.duration = 4.0;
  piece.coefficients << 0.0, 0.5, 0.02, 0.01, -0.003, 0.0002,  //
      0.0, 0.1, 0.06, -0.02, 0.002, -0.00005;
  PlannedTrajectory t;
  t.start_time = from_seconds(10.0);
  t.pieces = {piece};
  return t;
}

TEST(Flatness, RatesMatchFiniteDifferences) {
  const PlannedTrajectory trajectory = generic_piece();
  const TimeNs h = 1'000'000;  // 1 ms
  for (const double local : {0.5, 1.7, 3.2}) {
    const TimeNs t = trajectory.start_time + from_seconds(local);
    const FlatOutputs o = *flat_outputs_at(trajectory, t);
    // p''' against the difference of p''.
    const Eigen::Vector2d jerk_fd =
        (trajectory.acceleration_at(t + h) - trajectory.acceleration_at(t - h)) /
        (2.0 * to_seconds(h));
    EXPECT_NEAR((o.jerk - jerk_fd).norm(), 0.0, 1e-6);
    const FlatState s = flat(o);
    const FlatState before = flat(*flat_outputs_at(trajectory, t - h));
    const FlatState after = flat(*flat_outputs_at(trajectory, t + h));
    const double dt = 2.0 * to_seconds(h);
    EXPECT_NEAR(s.curvature_rate, (after.curvature - before.curvature) / dt, 1e-5);
    EXPECT_NEAR(s.steering_rate, (after.steering - before.steering) / dt, 1e-5);
    EXPECT_NEAR(s.yaw_rate, std::remainder(after.heading - before.heading, 2 * kPi) / dt, 1e-5);
    EXPECT_NEAR(s.acceleration, (after.speed - before.speed) / dt, 1e-5);
    EXPECT_GT(std::abs(s.curvature_rate), 1e-3);  // the piece really bends non-uniformly
    EXPECT_NEAR(s.yaw_rate, s.curvature * s.speed, 1e-12);
  }
}

TEST(Flatness, NearZeroSpeedKeepsTheFallbackHeadingAndZeroCurvature) {
  FlatOutputs at_rest;
  at_rest.position = {1.0, 1.0};
  at_rest.acceleration = {0.0, 2.0};  // starting to move along +y
  at_rest.jerk = {1.0, -3.0};
  const FlatState s = flat(at_rest, 3.0 * kPi);  // wrapped to pi
  EXPECT_FALSE(s.heading_defined);
  EXPECT_NEAR(std::abs(s.heading), kPi, 1e-12);
  EXPECT_EQ(s.speed, 0.0);
  EXPECT_EQ(s.curvature, 0.0);
  EXPECT_EQ(s.steering, 0.0);
  EXPECT_EQ(s.steering_rate, 0.0);
  EXPECT_EQ(s.yaw_rate, 0.0);
  EXPECT_NEAR(s.acceleration, 0.0, 1e-12);  // p'' is perpendicular to the held heading
  // A tiny speed with a large sideways acceleration: still defined as above, never NaN or inf.
  at_rest.velocity = {1e-300, 0.0};
  at_rest.acceleration = {0.0, 1e3};
  const FlatState tiny = flat(at_rest, 0.25);
  EXPECT_FALSE(tiny.heading_defined);
  EXPECT_EQ(tiny.heading, 0.25);
  EXPECT_EQ(tiny.curvature, 0.0);
  // Just above the epsilon the curvature is large but finite and the steering stays below pi/2.
  at_rest.velocity = {0.011, 0.0};
  const FlatState slow = flat(at_rest);
  EXPECT_TRUE(slow.heading_defined);
  EXPECT_GT(slow.curvature, 1e6);
  EXPECT_LT(slow.steering, kPi / 2.0);
  EXPECT_TRUE(std::isfinite(slow.steering_rate));
}

// Leaving rest while turning (0.5 m/s^2 forward, 0.2 m/s^3 lateral jerk): just above min_speed
// kappa = 20 1/m and delta' = -15 rad/s. Clamped to the vehicle's kappa_max, the steering is the
// limit's and its rate 0.
TEST(Flatness, CurvatureBeyondTheLimitIsClampedBeforeTheAtan) {
  FlatOutputs start;
  start.velocity = {0.01, 0.0};
  start.acceleration = {0.5, 0.0};
  start.jerk = {0.0, 0.2};
  start.velocity.y() = 0.2 * (0.01 / 0.5) * (0.01 / 0.5) / 2.0;  // at t = v / a
  start.acceleration.y() = 0.2 * (0.01 / 0.5);
  const FlatState raw = flat(start);
  EXPECT_GT(raw.curvature, 19.0);
  EXPECT_LT(raw.steering_rate, -14.0);
  EXPECT_FALSE(raw.curvature_limited);
  const VehicleOptions vehicle;
  FlatnessOptions limited;
  limited.max_curvature = vehicle.max_curvature();
  const FlatState s = *flat_state(start, 0.0, limited);
  EXPECT_TRUE(s.curvature_limited);
  EXPECT_DOUBLE_EQ(s.curvature, vehicle.max_curvature());
  EXPECT_NEAR(s.steering, vehicle.max_steering_angle, 1e-12);
  EXPECT_EQ(s.curvature_rate, 0.0);
  EXPECT_EQ(s.steering_rate, 0.0);
  EXPECT_NEAR(s.yaw_rate, s.curvature * s.speed, 1e-15);
  EXPECT_EQ(s.heading, raw.heading);  // the rest is untouched
  EXPECT_EQ(s.acceleration, raw.acceleration);
  // Turning right: the same with the sign.
  start.velocity.y() = -start.velocity.y();
  start.acceleration.y() = -start.acceleration.y();
  EXPECT_DOUBLE_EQ(flat_state(start, 0.0, limited)->curvature, -vehicle.max_curvature());
  // Within the limit nothing changes.
  const FlatState circle_limited = *flat_state(circle(1.0, 0.5, 0.3), 0.0, limited);
  EXPECT_FALSE(circle_limited.curvature_limited);
  EXPECT_NEAR(circle_limited.curvature, 1.0, 1e-12);
  // The limit must be > 0 (infinity: none).
  limited.max_curvature = 0.0;
  EXPECT_FALSE(flat_state(start, 0.0, limited).ok());
  limited.max_curvature = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(flat_state(start, 0.0, limited).ok());
  limited.max_curvature = std::numeric_limits<double>::infinity();
  EXPECT_TRUE(flat_state(start, 0.0, limited).ok());
}

TEST(Flatness, RejectsNonFiniteInputAndBadOptions) {
  FlatOutputs o = circle(1.0, 1.0, 0.0);
  EXPECT_TRUE(flat_state(o, 0.0).ok());
  o.jerk.x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(flat_state(o, 0.0).ok());
  FlatOutputs rest;
  EXPECT_FALSE(flat_state(rest, std::numeric_limits<double>::infinity()).ok());
  // The fallback is only read at rest.
  EXPECT_TRUE(flat_state(circle(1.0, 1.0, 0.0), std::numeric_limits<double>::quiet_NaN()).ok());
  FlatnessOptions bad;
  bad.min_speed = 0.0;
  EXPECT_FALSE(flat_state(circle(1.0, 1.0, 0.0), 0.0, bad).ok());
  bad = FlatnessOptions{};
  bad.wheelbase = -0.1;
  EXPECT_FALSE(flat_state(circle(1.0, 1.0, 0.0), 0.0, bad).ok());
  // Overflowing derivatives are refused rather than returned as inf.
  FlatOutputs huge;
  huge.velocity = {0.02, 0.0};
  huge.acceleration = {1e300, 1e300};
  EXPECT_FALSE(flat_state(huge, 0.0).ok());
}

TEST(Flatness, TrajectorySamplesHoldTheEndsWithZeroDerivatives) {
  const PlannedTrajectory trajectory = generic_piece();
  EXPECT_FALSE(flat_outputs_at(PlannedTrajectory{}, 0).ok());
  const FlatOutputs before = *flat_outputs_at(trajectory, trajectory.start_time - 5);
  EXPECT_EQ(before.position, trajectory.position_at(trajectory.start_time));
  EXPECT_TRUE(before.velocity.isZero() && before.acceleration.isZero() && before.jerk.isZero());
  const FlatOutputs after = *flat_outputs_at(trajectory, trajectory.end_time() + 5);
  EXPECT_EQ(after.position, trajectory.position_at(trajectory.end_time()));
  EXPECT_TRUE(after.jerk.isZero());
  PlannedTrajectory broken = trajectory;
  broken.pieces[0].coefficients(0, 3) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(flat_outputs_at(broken, trajectory.start_time + from_seconds(1.0)).ok());
}

TEST(Flatness, JerkIsReadFromTheRightPiece) {
  // Two pieces with different cubic terms; the jerk changes at the junction.
  QuinticPiece first;
  first.duration = 1.0;
  first.coefficients(0, 1) = 0.5;
  first.coefficients(1, 3) = 0.1;  // y''' = 0.6
  QuinticPiece second;
  second.duration = 1.0;
  second.coefficients(0, 1) = 0.5;
  second.coefficients(1, 3) = -0.2;  // y''' = -1.2
  PlannedTrajectory t;
  t.pieces = {first, second};
  EXPECT_NEAR(flat_outputs_at(t, from_seconds(0.5))->jerk.y(), 0.6, 1e-12);
  EXPECT_NEAR(flat_outputs_at(t, from_seconds(1.5))->jerk.y(), -1.2, 1e-12);
  EXPECT_NEAR(flat_outputs_at(t, from_seconds(2.0))->jerk.y(), -1.2, 1e-12);  // the end
}

}  // namespace
}  // namespace react::vehicle
