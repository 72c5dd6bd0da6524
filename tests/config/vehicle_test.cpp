#include "react/config/vehicle.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "test_support.hpp"

namespace react::config {
namespace {

using testing::error_text;

std::string vehicle_error(std::string_view yaml) {
  return error_text([&] { parse_vehicle(yaml, "config/vehicle.yaml"); });
}

TEST(Vehicle, DefaultsAreThePapersRobots) {
  const VehicleConfig vehicle = parse_vehicle("{}", "v");
  EXPECT_DOUBLE_EQ(vehicle.dimensions.length, 0.22);
  EXPECT_DOUBLE_EQ(vehicle.dimensions.width, 0.19);
  EXPECT_DOUBLE_EQ(vehicle.dimensions.height, 0.13);
  EXPECT_DOUBLE_EQ(vehicle.wheelbase, 0.15);
  EXPECT_DOUBLE_EQ(vehicle.limits.max_speed, 1.0);
  EXPECT_DOUBLE_EQ(vehicle.limits.max_acceleration, 2.0);
  EXPECT_DOUBLE_EQ(vehicle.limits.max_steering_angle, 0.5);
  EXPECT_DOUBLE_EQ(vehicle.limits.max_steering_rate, 3.0);
  EXPECT_DOUBLE_EQ(vehicle.actuators.speed_time_constant, 0.1);
  EXPECT_DOUBLE_EQ(vehicle.actuators.steering_time_constant, 0.05);
  EXPECT_DOUBLE_EQ(vehicle.max_curvature(), std::tan(0.5) / 0.15);
}

TEST(Vehicle, ReadsEveryKey) {
  const VehicleConfig vehicle = parse_vehicle(R"(
dimensions: {length: 0.5, width: 0.3, height: 0.2}
wheelbase: 0.32
limits: {max_speed: 2, max_acceleration: 1.5, max_steering_angle: 0.4, max_steering_rate: 1}
actuators: {speed_time_constant: 0, steering_time_constant: 0.2}
)",
                                              "v");
  EXPECT_DOUBLE_EQ(vehicle.dimensions.length, 0.5);
  EXPECT_DOUBLE_EQ(vehicle.dimensions.width, 0.3);
  EXPECT_DOUBLE_EQ(vehicle.dimensions.height, 0.2);
  EXPECT_DOUBLE_EQ(vehicle.wheelbase, 0.32);
  EXPECT_DOUBLE_EQ(vehicle.limits.max_speed, 2.0);
  EXPECT_DOUBLE_EQ(vehicle.limits.max_acceleration, 1.5);
  EXPECT_DOUBLE_EQ(vehicle.limits.max_steering_angle, 0.4);
  EXPECT_DOUBLE_EQ(vehicle.limits.max_steering_rate, 1.0);
  EXPECT_DOUBLE_EQ(vehicle.actuators.speed_time_constant, 0.0);
  EXPECT_DOUBLE_EQ(vehicle.actuators.steering_time_constant, 0.2);
  EXPECT_DOUBLE_EQ(vehicle.max_curvature(), std::tan(0.4) / 0.32);
}

TEST(Vehicle, WheelbaseMustBePositive) {
  EXPECT_EQ(vehicle_error("wheelbase: -1\n"),
            "config/vehicle.yaml: wheelbase: must be > 0, got -1 (line 1, column 12)");
  EXPECT_EQ(vehicle_error("wheelbase: 0\n"),
            "config/vehicle.yaml: wheelbase: must be > 0, got 0 (line 1, column 12)");
}

TEST(Vehicle, WheelbaseAtMostTheLength) {
  EXPECT_EQ(vehicle_error("wheelbase: 0.3\n"),
            "config/vehicle.yaml: wheelbase: must be <= dimensions.length (0.22), got 0.3 "
            "(line 1, column 12)");
  EXPECT_NO_THROW(parse_vehicle("wheelbase: 0.22\n", "v"));
}

TEST(Vehicle, DimensionsMustBePositive) {
  EXPECT_EQ(vehicle_error("dimensions:\n  width: 0\n"),
            "config/vehicle.yaml: dimensions.width: must be > 0, got 0 (line 2, column 10)");
  EXPECT_EQ(vehicle_error("dimensions: [0.22, 0.19]\n"),
            "config/vehicle.yaml: dimensions: expected map, got sequence (line 1, column 13)");
}

TEST(Vehicle, SteeringAngleBelowAQuarterTurn) {
  EXPECT_EQ(vehicle_error("limits: {max_steering_angle: 1.6}\n"),
            "config/vehicle.yaml: limits.max_steering_angle: must be in (0, pi/2), got 1.6 "
            "(line 1, column 30)");
  EXPECT_EQ(vehicle_error("limits: {max_steering_angle: 0}\n"),
            "config/vehicle.yaml: limits.max_steering_angle: must be in (0, pi/2), got 0 "
            "(line 1, column 30)");
  EXPECT_NO_THROW(parse_vehicle("limits: {max_steering_angle: 1.57}\n", "v"));
}

TEST(Vehicle, LimitsMustBePositive) {
  EXPECT_EQ(vehicle_error("limits: {max_speed: 0}\n"),
            "config/vehicle.yaml: limits.max_speed: must be > 0, got 0 (line 1, column 21)");
  EXPECT_EQ(vehicle_error("limits: {max_acceleration: -2}\n"),
            "config/vehicle.yaml: limits.max_acceleration: must be > 0, got -2 "
            "(line 1, column 28)");
  EXPECT_EQ(vehicle_error("limits: {max_steering_rate: 0}\n"),
            "config/vehicle.yaml: limits.max_steering_rate: must be > 0, got 0 "
            "(line 1, column 29)");
}

TEST(Vehicle, TimeConstantsNonNegative) {
  EXPECT_EQ(vehicle_error("actuators: {steering_time_constant: -0.01}\n"),
            "config/vehicle.yaml: actuators.steering_time_constant: must be >= 0, got -0.01 "
            "(line 1, column 37)");
}

}  // namespace
}  // namespace react::config
