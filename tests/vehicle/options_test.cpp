#include "react/vehicle/options.hpp"

#include <gtest/gtest.h>

#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "react/config/vehicle.hpp"

namespace react::vehicle {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

void expect_same_as(const VehicleOptions& options, const config::VehicleConfig& config) {
  EXPECT_EQ(options.wheelbase, config.wheelbase);
  EXPECT_EQ(options.length, config.dimensions.length);
  EXPECT_EQ(options.width, config.dimensions.width);
  EXPECT_EQ(options.max_speed, config.limits.max_speed);
  EXPECT_EQ(options.max_acceleration, config.limits.max_acceleration);
  EXPECT_EQ(options.max_steering_angle, config.limits.max_steering_angle);
  EXPECT_EQ(options.max_steering_rate, config.limits.max_steering_rate);
  EXPECT_EQ(options.speed_time_constant, config.actuators.speed_time_constant);
  EXPECT_EQ(options.steering_time_constant, config.actuators.steering_time_constant);
  EXPECT_EQ(options.max_curvature(), config.max_curvature());
}

// react_vehicle has its own options struct (it does not depend on react_config); its defaults
// must stay the shipped vehicle.yaml's and VehicleConfig's.
TEST(VehicleOptions, DefaultsAreVehicleYamls) {
  expect_same_as(VehicleOptions{}, config::load_vehicle(REACT_SOURCE_DIR "/config/vehicle.yaml"));
  expect_same_as(VehicleOptions{}, config::VehicleConfig{});
}

TEST(VehicleOptions, DefaultsValidateAndPlaceTheAxlesInTheMiddleOfTheBody) {
  const VehicleOptions options;
  EXPECT_TRUE(validate(options).ok());
  EXPECT_DOUBLE_EQ(options.rear_overhang, 0.5 * (options.length - options.wheelbase));
  EXPECT_NEAR(options.max_curvature(), 3.642, 1e-3);
}

TEST(VehicleOptions, EveryRuleIsChecked) {
  struct Case {
    std::string field;
    std::function<void(VehicleOptions&)> breaks;
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<Case> cases = {
      {"wheelbase", [](VehicleOptions& o) { o.wheelbase = 0.0; }},
      {"wheelbase", [](VehicleOptions& o) { o.wheelbase = 0.3; }},  // longer than the body
      {"length", [nan](VehicleOptions& o) { o.length = nan; }},
      {"width", [](VehicleOptions& o) { o.width = -0.1; }},
      {"rear_overhang", [](VehicleOptions& o) { o.rear_overhang = -0.01; }},
      {"rear_overhang", [](VehicleOptions& o) { o.rear_overhang = 0.1; }},
      {"max_speed", [](VehicleOptions& o) { o.max_speed = 0.0; }},
      {"max_acceleration", [](VehicleOptions& o) { o.max_acceleration = kInf; }},
      {"max_steering_angle", [](VehicleOptions& o) { o.max_steering_angle = 1.6; }},
      {"max_steering_rate", [](VehicleOptions& o) { o.max_steering_rate = 0.0; }},
      {"speed_time_constant", [](VehicleOptions& o) { o.speed_time_constant = -1.0; }},
      {"steering_time_constant", [nan](VehicleOptions& o) { o.steering_time_constant = nan; }},
  };
  for (const Case& c : cases) {
    VehicleOptions options;
    c.breaks(options);
    const auto result = validate(options);
    ASSERT_FALSE(result.ok()) << c.field;
    EXPECT_NE(result.error().message.find(c.field), std::string::npos) << result.error().message;
  }
}

}  // namespace
}  // namespace react::vehicle
