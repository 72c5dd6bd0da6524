// The virtual drive's motor: ramps like CiA 402's profile modes, then a first-order lag.

#include "react/canopen/motor_model.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace react::canopen {
namespace {

MotorRamps ramps(double max_velocity, double acceleration, double deceleration) {
  MotorRamps r;
  r.max_velocity = max_velocity;
  r.acceleration = acceleration;
  r.deceleration = deceleration;
  return r;
}

TEST(MotorModel, VelocityRampsThenLags) {
  MotorModel motor(MotorModel::Loop::kVelocity, 0.0);  // no lag: the demand itself
  const MotorRamps r = ramps(1000.0, 100.0, 400.0);
  for (int i = 0; i < 500; ++i) motor.track(500.0, r, 0.001);
  EXPECT_NEAR(motor.velocity(), 50.0, 1e-9);  // 0.5 s at 100/s^2
  for (int i = 0; i < 5000; ++i) motor.track(500.0, r, 0.001);
  EXPECT_NEAR(motor.velocity(), 500.0, 1e-9);
  // Slowing down uses the deceleration.
  for (int i = 0; i < 500; ++i) motor.track(0.0, r, 0.001);
  EXPECT_NEAR(motor.velocity(), 300.0, 1e-9);
  // Clamped to the max velocity.
  for (int i = 0; i < 20000; ++i) motor.track(5000.0, r, 0.001);
  EXPECT_NEAR(motor.velocity(), 1000.0, 1e-9);
}

TEST(MotorModel, FirstOrderLagReachesTheStepResponse) {
  MotorModel motor(MotorModel::Loop::kVelocity, 0.1);
  const MotorRamps r = ramps(1e9, 1e9, 1e9);  // instant demand
  for (int i = 0; i < 100; ++i) motor.track(100.0, r, 0.001);
  EXPECT_NEAR(motor.velocity(), 100.0 * (1.0 - std::exp(-1.0)), 1e-6);  // one tau
  EXPECT_GT(motor.position(), 0.0);
}

TEST(MotorModel, PositionFollowsATrapezoid) {
  MotorModel motor(MotorModel::Loop::kPosition, 0.0);
  const MotorRamps r = ramps(100.0, 1000.0, 1000.0);
  double peak = 0.0;
  for (int i = 0; i < 3000; ++i) {
    motor.track(200.0, r, 0.001);
    peak = std::max(peak, std::abs(motor.demand_velocity()));
  }
  EXPECT_DOUBLE_EQ(motor.position(), 200.0);
  EXPECT_EQ(motor.demand_velocity(), 0.0);
  EXPECT_LE(peak, 100.0 + 1e-9);
  EXPECT_GT(peak, 99.0);  // it cruised at the profile velocity
  EXPECT_TRUE(motor.at_rest(1.0));
  // And back, without overshooting.
  double lowest = 1e9;
  for (int i = 0; i < 5000; ++i) {
    motor.track(-50.0, r, 0.001);
    lowest = std::min(lowest, motor.position());
  }
  EXPECT_DOUBLE_EQ(motor.position(), -50.0);
  EXPECT_GE(lowest, -50.0 - 1e-9);
}

TEST(MotorModel, RampToStopAndCoast) {
  MotorModel motor(MotorModel::Loop::kVelocity, 0.0);
  const MotorRamps r = ramps(1e9, 1e9, 1e9);
  motor.track(1000.0, r, 0.001);
  ASSERT_NEAR(motor.velocity(), 1000.0, 1e-9);
  for (int i = 0; i < 100; ++i) motor.ramp_to_stop(5000.0, 0.001);
  EXPECT_NEAR(motor.velocity(), 500.0, 1e-9);
  for (int i = 0; i < 200; ++i) motor.ramp_to_stop(5000.0, 0.001);
  EXPECT_TRUE(motor.at_rest(1e-9));

  MotorModel coasting(MotorModel::Loop::kVelocity, 0.05);
  for (int i = 0; i < 1000; ++i) coasting.track(1000.0, ramps(1e9, 1e9, 1e9), 0.001);
  for (int i = 0; i < 50; ++i) coasting.coast(0.001);
  EXPECT_NEAR(coasting.velocity(), 1000.0 * std::exp(-1.0), 1.0);  // decays with tau

  MotorModel steering(MotorModel::Loop::kPosition, 0.01, 300.0);
  steering.coast(0.001);
  EXPECT_EQ(steering.position(), 300.0);  // a position loop without power holds
  EXPECT_EQ(steering.velocity(), 0.0);
}

}  // namespace
}  // namespace react::canopen
