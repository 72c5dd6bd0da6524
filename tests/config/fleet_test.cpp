#include "react/config/fleet.hpp"

#include <gtest/gtest.h>

#include <string>

#include "test_support.hpp"

namespace react::config {
namespace {

using testing::error_text;

std::string fleet_error(std::string_view yaml) {
  return error_text([&] { parse_fleet(yaml, "config/fleet.yaml"); });
}

TEST(Fleet, ParsesWithDefaults) {
  const FleetConfig fleet = parse_fleet(R"(name: lab
robots:
  - id: 4
    can: {interface: can0}
  - id: 2
    name: left
    can: {bus: udp, interface: bus-two, traction_node: 10, steering_node: 11}
)",
                                        "fleet.yaml");
  EXPECT_EQ(fleet.source, "fleet.yaml");
  EXPECT_EQ(fleet.name, "lab");
  ASSERT_EQ(fleet.robots.size(), 2U);
  EXPECT_EQ(fleet.robots[0].id, 4U);
  EXPECT_EQ(fleet.robots[0].name, "robot4");
  EXPECT_EQ(fleet.robots[0].can.bus, CanBusKind::kSocketCan);
  EXPECT_EQ(fleet.robots[0].can.interface, "can0");
  EXPECT_EQ(fleet.robots[0].can.traction_node, 1);
  EXPECT_EQ(fleet.robots[0].can.steering_node, 2);
  EXPECT_EQ(fleet.robots[1].name, "left");
  EXPECT_EQ(fleet.robots[1].can.bus, CanBusKind::kUdp);
  EXPECT_EQ(fleet.robots[1].can.interface, "bus-two");
  EXPECT_EQ(fleet.robots[1].can.traction_node, 10);
  EXPECT_EQ(fleet.robots[1].can.steering_node, 11);

  EXPECT_EQ(fleet.robot_ids(), (std::vector<RobotId>{4, 2}));
  ASSERT_NE(fleet.find_robot(2), nullptr);
  EXPECT_EQ(fleet.find_robot(2)->name, "left");
  EXPECT_EQ(fleet.find_robot(3), nullptr);
}

TEST(Fleet, UdpAddressCarriesTheUserSpaceBusBeyondThisHost) {
  const FleetConfig fleet = parse_fleet(R"(name: lab
robots:
  - {id: 1, can: {bus: udp, interface: b1, udp_address: 10.77.0.255}}
  - {id: 2, can: {bus: udp, interface: b2}}
)",
                                        "fleet.yaml");
  EXPECT_EQ(fleet.robots[0].can.udp_address, "10.77.0.255");
  EXPECT_FALSE(fleet.robots[1].can.udp_address.has_value());
  EXPECT_NE(fleet_error("name: lab\nrobots:\n  - {id: 1, can: {bus: udp, interface: b, "
                        "udp_address: ten.0.0.255}}\n")
                .find("robots[0].can.udp_address: must be an IPv4 address"),
            std::string::npos);
  EXPECT_NE(fleet_error("name: lab\nrobots:\n  - {id: 1, can: {interface: can0, "
                        "udp_address: 10.0.0.255}}\n")
                .find("robots[0].can.udp_address: is only for bus: udp"),
            std::string::npos);
}

TEST(Fleet, BusNames) {
  EXPECT_EQ(to_string(CanBusKind::kSocketCan), "socketcan");
  EXPECT_EQ(to_string(CanBusKind::kUdp), "udp");
}

// The issue's example, literally.
TEST(Fleet, InterfaceOfTheWrongType) {
  EXPECT_EQ(fleet_error(R"(name: lab
robots:
  - {id: 1, can: {interface: can0}}
  - {id: 2, can: {interface: can1}}
  - {id: 3, can: {interface: can2}}
  - id: 4
    can:
      interface: {name: can3}
)"),
            "config/fleet.yaml: robots[3].can.interface: expected string, got map "
            "(line 8, column 18)");
}

TEST(Fleet, MissingRequiredKeys) {
  EXPECT_EQ(fleet_error("robots:\n  - {id: 1, can: {interface: can0}}\n"),
            "config/fleet.yaml: name: missing required key (line 1, column 1)");
  EXPECT_EQ(fleet_error("name: lab\n"),
            "config/fleet.yaml: robots: missing required key (line 1, column 1)");
  EXPECT_EQ(fleet_error("name: lab\nrobots:\n  - {can: {interface: can0}}\n"),
            "config/fleet.yaml: robots[0].id: missing required key (line 3, column 5)");
  EXPECT_EQ(fleet_error("name: lab\nrobots:\n  - id: 1\n    can:\n      bus: udp\n"),
            "config/fleet.yaml: robots[0].can.interface: missing required key "
            "(line 5, column 7)");
  EXPECT_EQ(fleet_error("name: lab\nrobots:\n  - {id: 1}\n"),
            "config/fleet.yaml: robots[0].can: missing required key (line 3, column 5)");
}

TEST(Fleet, UnknownKeys) {
  EXPECT_EQ(fleet_error("name: lab\nrobot:\n  - {id: 1, can: {interface: can0}}\n"),
            "config/fleet.yaml: robots: missing required key (line 1, column 1)");
  EXPECT_EQ(fleet_error("name: lab\nrobots:\n  - {id: 1, can: {interface: can0}}\nrobot: []\n"),
            "config/fleet.yaml: robot: unknown key (expected one of: name, drives, robots) "
            "(line 4, column 1)");
  EXPECT_EQ(fleet_error("name: lab\nrobots:\n  - {id: 1, nmae: x, can: {interface: can0}}\n"),
            "config/fleet.yaml: robots[0].nmae: unknown key (expected one of: id, name, can, "
            "drives) "
            "(line 3, column 13)");
  EXPECT_EQ(fleet_error("name: lab\nrobots:\n  - id: 1\n    can:\n      interfce: can0\n"
                        "      interface: can0\n"),
            "config/fleet.yaml: robots[0].can.interfce: unknown key (expected one of: bus, "
            "interface, traction_node, steering_node, udp_address) (line 5, column 7)");
}

TEST(Fleet, RobotIdRange) {
  EXPECT_EQ(fleet_error("name: lab\nrobots:\n  - {id: 0, can: {interface: can0}}\n"),
            "config/fleet.yaml: robots[0].id: must be >= 1, got 0 (line 3, column 10)");
  EXPECT_EQ(fleet_error("name: lab\nrobots:\n  - {id: -3, can: {interface: can0}}\n"),
            "config/fleet.yaml: robots[0].id: must be >= 1, got -3 (line 3, column 10)");
}

TEST(Fleet, DuplicateRobotId) {
  EXPECT_EQ(fleet_error(R"(name: lab
robots:
  - {id: 3, can: {interface: can0, traction_node: 1, steering_node: 2}}
  - {id: 4, can: {interface: can0, traction_node: 3, steering_node: 4}}
  - {id: 3, can: {interface: can0, traction_node: 5, steering_node: 6}}
)"),
            "config/fleet.yaml: robots[2].id: duplicate robot id 3 (also robots[0]) "
            "(line 5, column 10)");
}

TEST(Fleet, DuplicateRobotName) {
  EXPECT_EQ(fleet_error(R"(name: lab
robots:
  - {id: 1, can: {interface: can1}}
  - {id: 2, name: robot1, can: {interface: can2}}
)"),
            "config/fleet.yaml: robots[1].name: duplicate robot name 'robot1' (also robots[0]) "
            "(line 4, column 19)");
  EXPECT_EQ(fleet_error("name: lab\nrobots:\n  - {id: 1, name: '', can: {interface: can1}}\n"),
            "config/fleet.yaml: robots[0].name: must not be empty (line 3, column 19)");
}

TEST(Fleet, RobotCount) {
  EXPECT_EQ(fleet_error("name: lab\nrobots: []\n"),
            "config/fleet.yaml: robots: must have at least 1 element, got 0 (line 2, column 9)");
  std::string yaml = "name: lab\nrobots:\n";
  for (int id = 1; id <= 257; ++id) {
    yaml += "  - {id: " + std::to_string(id) + ", can: {bus: udp, interface: bus" +
            std::to_string(id) + "}}\n";
  }
  EXPECT_EQ(fleet_error(yaml),
            "config/fleet.yaml: robots: must have at most 256 elements, got 257 "
            "(line 3, column 3)");
  EXPECT_EQ(fleet_error("name: lab\nrobots: {id: 1}\n"),
            "config/fleet.yaml: robots: expected sequence, got map (line 2, column 9)");
  EXPECT_EQ(fleet_error("name: lab\nrobots:\n  - 1\n"),
            "config/fleet.yaml: robots[0]: expected map, got '1' (line 3, column 5)");
}

TEST(Fleet, BadBusName) {
  EXPECT_EQ(fleet_error("name: lab\nrobots:\n  - {id: 1, can: {bus: can, interface: can0}}\n"),
            "config/fleet.yaml: robots[0].can.bus: expected socketcan or udp, got 'can' "
            "(line 3, column 24)");
}

TEST(Fleet, InterfaceName) {
  EXPECT_EQ(fleet_error("name: lab\nrobots:\n  - {id: 1, can: {interface: ''}}\n"),
            "config/fleet.yaml: robots[0].can.interface: must not be empty (line 3, column 30)");
  EXPECT_EQ(fleet_error("name: lab\nrobots:\n  - {id: 1, can: {interface: 'can 0'}}\n"),
            "config/fleet.yaml: robots[0].can.interface: must not contain whitespace, got "
            "'can 0' (line 3, column 30)");
  // 15 characters is the SocketCAN limit; the user-space bus has none.
  EXPECT_NO_THROW(
      parse_fleet("name: lab\nrobots:\n  - {id: 1, can: {interface: abcdefghijklmno}}\n", "f"));
  EXPECT_EQ(fleet_error("name: lab\nrobots:\n  - {id: 1, can: {interface: abcdefghijklmnop}}\n"),
            "config/fleet.yaml: robots[0].can.interface: must be at most 15 characters for "
            "socketcan, got 16 ('abcdefghijklmnop') (line 3, column 30)");
  EXPECT_NO_THROW(parse_fleet(
      "name: lab\nrobots:\n  - {id: 1, can: {bus: udp, interface: a-long-user-space-bus}}\n", "f"));
}

TEST(Fleet, NodeIds) {
  EXPECT_EQ(fleet_error("name: lab\nrobots:\n  - {id: 1, can: {interface: c, steering_node: 0}}\n"),
            "config/fleet.yaml: robots[0].can.steering_node: must be in [1, 127], got 0 "
            "(line 3, column 48)");
  EXPECT_EQ(fleet_error("name: lab\nrobots:\n  - {id: 1, can: {interface: c, traction_node: 2}}\n"),
            "config/fleet.yaml: robots[0].can.steering_node: must differ from traction_node (2) "
            "(line 3, column 18)");
}

TEST(Fleet, NodeIdsAreUniquePerInterface) {
  EXPECT_EQ(fleet_error(R"(name: lab
robots:
  - {id: 1, can: {interface: can0, traction_node: 1, steering_node: 2}}
  - {id: 2, can: {interface: can0, traction_node: 3, steering_node: 1}}
)"),
            "config/fleet.yaml: robots[1].can.steering_node: duplicate node id 1 on socketcan "
            "interface 'can0' (also robots[0].can.traction_node) (line 4, column 69)");
  // The same node ids on different interfaces, or on a UDP bus of the same name, are fine.
  const FleetConfig fleet = parse_fleet(R"(name: lab
robots:
  - {id: 1, can: {interface: can0}}
  - {id: 2, can: {interface: can1}}
  - {id: 3, can: {bus: udp, interface: can0}}
)",
                                        "f");
  EXPECT_EQ(fleet.robots.size(), 3U);
}

TEST(Fleet, DrivesDefaultToTheDocumentedValues) {
  const FleetConfig fleet =
      parse_fleet("name: lab\nrobots:\n  - {id: 1, can: {interface: can0}}\n", "f");
  EXPECT_EQ(fleet.drives, DriveConfig{});
  const DriveConfig& drives = fleet.robots[0].drives;
  EXPECT_EQ(drives, DriveConfig{});
  EXPECT_EQ(drives.master_node, 127);
  EXPECT_EQ(drives.wheel_radius, 0.03);
  EXPECT_EQ(drives.gear_ratio, 10.0);
  EXPECT_EQ(drives.traction_counts_per_radian, 1000.0);
  EXPECT_EQ(drives.steering_counts_per_radian, 10000.0);
  EXPECT_EQ(drives.max_speed, 1.0);
  EXPECT_EQ(drives.max_acceleration, 2.0);
  EXPECT_EQ(drives.quick_stop_deceleration, 6.0);
  EXPECT_EQ(drives.max_steering_angle, 0.5);
  EXPECT_EQ(drives.max_steering_rate, 3.0);
  EXPECT_EQ(drives.max_steering_acceleration, 30.0);
  EXPECT_EQ(drives.heartbeat_period_ms, 20U);
  EXPECT_EQ(drives.heartbeat_timeout_ms, 60U);
  EXPECT_EQ(drives.pdo_period_ms, 10U);
  EXPECT_EQ(drives.sdo_timeout_ms, 100U);
  EXPECT_EQ(drives.command_timeout_ms, 100U);
}

// Fleet-level drives are every robot's defaults; a robot's drives override them key by key.
TEST(Fleet, RobotDrivesOverrideTheFleetDefaults) {
  const FleetConfig fleet = parse_fleet(R"(name: lab
drives:
  wheel_radius: 0.05
  gear_ratio: 14.5
  traction_counts_per_radian: 651.9
  heartbeat_period_ms: 20
  heartbeat_timeout_ms: 60
robots:
  - {id: 1, can: {interface: can0}}
  - id: 2
    can: {interface: can1}
    drives: {wheel_radius: 0.04, master_node: 100, max_speed: 0.8, command_timeout_ms: 50}
)",
                                        "f");
  EXPECT_EQ(fleet.drives.wheel_radius, 0.05);
  const DriveConfig& first = fleet.robots[0].drives;
  EXPECT_EQ(first, fleet.drives);
  EXPECT_EQ(first.gear_ratio, 14.5);
  EXPECT_EQ(first.traction_counts_per_radian, 651.9);
  EXPECT_EQ(first.heartbeat_timeout_ms, 60U);
  const DriveConfig& second = fleet.robots[1].drives;
  EXPECT_EQ(second.wheel_radius, 0.04);
  EXPECT_EQ(second.master_node, 100);
  EXPECT_EQ(second.max_speed, 0.8);
  EXPECT_EQ(second.command_timeout_ms, 50U);
  EXPECT_EQ(second.gear_ratio, 14.5);          // inherited
  EXPECT_EQ(second.heartbeat_period_ms, 20U);  // inherited
  EXPECT_EQ(second.max_steering_angle, 0.5);   // default
}

TEST(Fleet, DriveValuesAreChecked) {
  EXPECT_EQ(fleet_error("name: lab\ndrives: {wheel_radius: 0}\nrobots:\n"
                        "  - {id: 1, can: {interface: can0}}\n"),
            "config/fleet.yaml: drives.wheel_radius: must be > 0, got 0 (line 2, column 24)");
  EXPECT_EQ(fleet_error("name: lab\nrobots:\n"
                        "  - {id: 1, can: {interface: can0}, drives: {gear_ratio: -2}}\n"),
            "config/fleet.yaml: robots[0].drives.gear_ratio: must be > 0, got -2 "
            "(line 3, column 58)");
  EXPECT_EQ(fleet_error("name: lab\nrobots:\n"
                        "  - {id: 1, can: {interface: can0}, drives: {max_steering_angle: 1.6}}\n"),
            "config/fleet.yaml: robots[0].drives.max_steering_angle: must be in (0, pi/2), got "
            "1.6 (line 3, column 66)");
  EXPECT_EQ(fleet_error("name: lab\ndrives: {heartbeat_period_ms: 70000}\nrobots:\n"
                        "  - {id: 1, can: {interface: can0}}\n"),
            "config/fleet.yaml: drives.heartbeat_period_ms: must be in [1, 65535], got 70000 "
            "(line 2, column 31)");
  EXPECT_EQ(fleet_error("name: lab\ndrives: {pdo_period_ms: 0}\nrobots:\n"
                        "  - {id: 1, can: {interface: can0}}\n"),
            "config/fleet.yaml: drives.pdo_period_ms: must be in [1, 1000], got 0 "
            "(line 2, column 25)");
  EXPECT_EQ(fleet_error("name: lab\ndrives: {sdo_timeout_ms: 1.5}\nrobots:\n"
                        "  - {id: 1, can: {interface: can0}}\n"),
            "config/fleet.yaml: drives.sdo_timeout_ms: expected integer, got '1.5' "
            "(line 2, column 26)");
  EXPECT_EQ(fleet_error("name: lab\ndrives: {wheel_radios: 0.03}\nrobots:\n"
                        "  - {id: 1, can: {interface: can0}}\n"),
            "config/fleet.yaml: drives.wheel_radios: unknown key (expected one of: master_node, "
            "wheel_radius, gear_ratio, traction_counts_per_radian, steering_counts_per_radian, "
            "max_speed, max_acceleration, quick_stop_deceleration, max_steering_angle, "
            "max_steering_rate, max_steering_acceleration, heartbeat_period_ms, "
            "heartbeat_timeout_ms, pdo_period_ms, sdo_timeout_ms, command_timeout_ms) "
            "(line 2, column 10)");
}

// CiA 301: a heartbeat consumer's time must exceed the producer's; checked on the merged
// values, at the level that broke it.
TEST(Fleet, HeartbeatTimeoutExceedsThePeriod) {
  EXPECT_EQ(fleet_error("name: lab\ndrives: {heartbeat_period_ms: 50, heartbeat_timeout_ms: 50}"
                        "\nrobots:\n  - {id: 1, can: {interface: can0}}\n"),
            "config/fleet.yaml: drives.heartbeat_timeout_ms: must be > heartbeat_period_ms (50), "
            "got 50 (line 2, column 57)");
  EXPECT_EQ(fleet_error("name: lab\nrobots:\n"
                        "  - {id: 1, can: {interface: can0}, drives: {heartbeat_period_ms: 80}}\n"),
            "config/fleet.yaml: robots[0].drives.heartbeat_timeout_ms: must be > "
            "heartbeat_period_ms (80), got 60 (line 3, column 45)");
}

// config/fleet.yaml says its drives block holds the defaults: hold it to that.
TEST(Fleet, ExampleDrivesAreTheDefaults) {
  const FleetConfig fleet = load_fleet(testing::config_dir() / "fleet.yaml");
  EXPECT_EQ(fleet.drives, DriveConfig{});
  for (const RobotConfig& robot : fleet.robots) EXPECT_EQ(robot.drives, DriveConfig{});
}

TEST(Fleet, MasterNodeIsNotADriveNode) {
  EXPECT_EQ(fleet_error("name: lab\nrobots:\n"
                        "  - {id: 1, can: {interface: can0}, drives: {master_node: 2}}\n"),
            "config/fleet.yaml: robots[0].drives.master_node: must differ from can.steering_node "
            "(2) (line 3, column 59)");
  EXPECT_EQ(
      fleet_error("name: lab\ndrives: {master_node: 5}\nrobots:\n"
                  "  - {id: 1, can: {interface: can0, traction_node: 5, steering_node: 6}}\n"),
      "config/fleet.yaml: robots[0].drives.master_node: must differ from can.traction_node "
      "(5) (line 4, column 5)");
  EXPECT_EQ(fleet_error("name: lab\ndrives: {master_node: 128}\nrobots:\n"
                        "  - {id: 1, can: {interface: can0}}\n"),
            "config/fleet.yaml: drives.master_node: must be in [1, 127], got 128 "
            "(line 2, column 23)");
}

}  // namespace
}  // namespace react::config
