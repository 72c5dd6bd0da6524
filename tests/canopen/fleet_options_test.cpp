// The fleet file's drives: every robot of config/fleet.yaml gives valid driver options, equal to
// the driver's own defaults (the file says its values are the defaults, and the two libraries
// document the same ones), and a robot with other drives is driven accordingly.

#include "react/canopen/fleet_options.hpp"

#include <gtest/gtest.h>

#include "react/config/fleet.hpp"
#include "rig.hpp"

namespace react::canopen::test {
namespace {

TEST(FleetOptions, TheExampleFleetGivesTheDriversDefaults) {
  const config::FleetConfig fleet =
      config::load_fleet(std::string(REACT_SOURCE_DIR) + "/config/fleet.yaml");
  ASSERT_EQ(fleet.robots.size(), 7U);
  const Cia402DriverOptions defaults;
  for (const config::RobotConfig& robot : fleet.robots) {
    const Cia402DriverOptions o = driver_options(robot);
    EXPECT_TRUE(validate(o).ok()) << robot.name;
    EXPECT_EQ(o.traction_node, defaults.traction_node);
    EXPECT_EQ(o.steering_node, defaults.steering_node);
    EXPECT_EQ(o.master_node, defaults.master_node);
    EXPECT_EQ(o.traction.wheel_radius, defaults.traction.wheel_radius);
    EXPECT_EQ(o.traction.gear_ratio, defaults.traction.gear_ratio);
    EXPECT_EQ(o.traction.counts_per_radian, defaults.traction.counts_per_radian);
    EXPECT_EQ(o.steering.counts_per_radian, defaults.steering.counts_per_radian);
    EXPECT_EQ(o.max_speed, defaults.max_speed);
    EXPECT_EQ(o.max_acceleration, defaults.max_acceleration);
    EXPECT_EQ(o.quick_stop_deceleration, defaults.quick_stop_deceleration);
    EXPECT_EQ(o.max_steering_angle, defaults.max_steering_angle);
    EXPECT_EQ(o.max_steering_rate, defaults.max_steering_rate);
    EXPECT_EQ(o.max_steering_acceleration, defaults.max_steering_acceleration);
    EXPECT_EQ(o.heartbeat_period, defaults.heartbeat_period);
    EXPECT_EQ(o.heartbeat_timeout, defaults.heartbeat_timeout);
    EXPECT_EQ(o.pdo_period, defaults.pdo_period);
    EXPECT_EQ(o.sdo_timeout, defaults.sdo_timeout);
    EXPECT_EQ(o.command_timeout, defaults.command_timeout);
  }
}

TEST(FleetOptions, ARobotsOwnDrivesReachTheDrives) {
  const config::FleetConfig fleet = config::parse_fleet(R"(name: lab
robots:
  - id: 1
    can: {bus: udp, interface: x, traction_node: 10, steering_node: 11}
    drives: {master_node: 100, wheel_radius: 0.05, gear_ratio: 20, heartbeat_period_ms: 50,
             heartbeat_timeout_ms: 150, max_steering_angle: 0.4}
)",
                                                        "fleet.yaml");
  RigOptions options = default_rig_options();
  options.driver = driver_options(fleet.robots[0]);
  options.traction.node = 10;
  options.steering.node = 11;
  Rig rig(loopback_factory(), options);
  ASSERT_TRUE(rig.bring_up()) << rig.driver->status().last_error;
  EXPECT_EQ(rig.traction->parameters().consumer_heartbeat, 100U << 16 | 150U);
  EXPECT_EQ(rig.traction->parameters().producer_heartbeat_ms, 50);
  rig.control(0.5, 1.0);
  rig.sim.run_for(kSecond);
  // 0.5 m/s / 0.05 m * 20 * 1000 counts/rad = 200000 counts/s; steering clamped to 0.4 rad.
  EXPECT_EQ(rig.traction->setpoint(), 200000);
  EXPECT_EQ(rig.steering->setpoint(), 4000);
  EXPECT_NEAR(rig.driver->status().speed, 0.5, 1e-3);
}

}  // namespace
}  // namespace react::canopen::test
