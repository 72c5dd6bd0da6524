// Behaviour every loader shares (the internal reader), exercised through the public parse_*
// functions: YAML syntax, document shape, scalar types, unknown and duplicate keys.

#include <gtest/gtest.h>

#include "react/config/fleet.hpp"
#include "react/config/scenario.hpp"
#include "react/config/vehicle.hpp"
#include "test_support.hpp"

namespace react::config {
namespace {

using testing::data_file;
using testing::error_text;

std::string vehicle_error(std::string_view yaml) {
  return error_text([&] { parse_vehicle(yaml, "vehicle.yaml"); });
}

TEST(Reader, SyntaxErrorGivesPositionAndYamlMessage) {
  EXPECT_EQ(vehicle_error("wheelbase: 0.15\nlimits: {max_speed: 1.0\n"),
            "vehicle.yaml: line 3, column 1: invalid YAML: end of map flow not found");
  EXPECT_EQ(vehicle_error("wheelbase: 0.15: 2\n"),
            "vehicle.yaml: line 1, column 16: invalid YAML: illegal map value");
}

TEST(Reader, SyntaxErrorInAFile) {
  EXPECT_EQ(
      error_text([] { load_vehicle(data_file("syntax_error.yaml")); }),
      data_file("syntax_error.yaml") + ": line 4, column 2: invalid YAML: end of map not found");
}

TEST(Reader, MissingFile) {
  EXPECT_EQ(error_text([] { load_vehicle(data_file("no_such_file.yaml")); }),
            data_file("no_such_file.yaml") + ": cannot open file");
}

TEST(Reader, DirectoryIsNotAFile) {
  EXPECT_EQ(error_text([] { load_vehicle(testing::data_dir()); }),
            testing::data_dir().string() + ": cannot open file: is a directory");
}

TEST(Reader, EmptyFileIsAnError) {
  EXPECT_EQ(vehicle_error(""), "vehicle.yaml: expected map, got empty file");
  EXPECT_EQ(vehicle_error("# only a comment\n"), "vehicle.yaml: expected map, got empty file");
}

TEST(Reader, TopLevelMustBeAMap) {
  EXPECT_EQ(vehicle_error("- 1\n- 2\n"),
            "vehicle.yaml: expected map, got sequence (line 1, column 1)");
  EXPECT_EQ(vehicle_error("0.15\n"), "vehicle.yaml: expected map, got '0.15' (line 1, column 1)");
}

TEST(Reader, OnlyOneDocument) {
  EXPECT_EQ(vehicle_error("wheelbase: 0.15\n---\nwheelbase: 0.12\n"),
            "vehicle.yaml: expected one YAML document, got 2 (line 3, column 1)");
}

TEST(Reader, UnknownKeyListsTheExpectedOnes) {
  EXPECT_EQ(vehicle_error("wheelbase: 0.15\nwheel_base: 0.15\n"),
            "vehicle.yaml: wheel_base: unknown key (expected one of: dimensions, wheelbase, "
            "limits, actuators) (line 2, column 1)");
  EXPECT_EQ(vehicle_error("limits:\n  max_sped: 1.0\n"),
            "vehicle.yaml: limits.max_sped: unknown key (expected one of: max_speed, "
            "max_acceleration, max_steering_angle, max_steering_rate) (line 2, column 3)");
}

TEST(Reader, DuplicateKey) {
  EXPECT_EQ(vehicle_error("wheelbase: 0.15\nlimits: {}\nwheelbase: 0.12\n"),
            "vehicle.yaml: wheelbase: duplicate key (first at line 1) (line 3, column 1)");
}

TEST(Reader, NumberTypeMismatch) {
  EXPECT_EQ(vehicle_error("wheelbase: [0.15]\n"),
            "vehicle.yaml: wheelbase: expected number, got sequence (line 1, column 12)");
  EXPECT_EQ(vehicle_error("wheelbase: {a: 1}\n"),
            "vehicle.yaml: wheelbase: expected number, got map (line 1, column 12)");
  EXPECT_EQ(vehicle_error("wheelbase: abc\n"),
            "vehicle.yaml: wheelbase: expected number, got 'abc' (line 1, column 12)");
  EXPECT_EQ(vehicle_error("wheelbase: 0.15m\n"),
            "vehicle.yaml: wheelbase: expected number, got '0.15m' (line 1, column 12)");
}

TEST(Reader, EmptyValueIsNullAndPointsAtTheKey) {
  EXPECT_EQ(vehicle_error("limits:\n  max_speed:\n"),
            "vehicle.yaml: limits.max_speed: expected number, got null (line 2, column 3)");
  EXPECT_EQ(vehicle_error("wheelbase: ~\n"),
            "vehicle.yaml: wheelbase: expected number, got null (line 1, column 1)");
}

TEST(Reader, QuotedNumberIsAString) {
  EXPECT_EQ(vehicle_error("wheelbase: '0.15'\n"),
            "vehicle.yaml: wheelbase: expected number, got quoted string '0.15' "
            "(line 1, column 12)");
}

TEST(Reader, NonFiniteNumbersAreRejected) {
  EXPECT_EQ(vehicle_error("wheelbase: .inf\n"),
            "vehicle.yaml: wheelbase: expected finite number, got '.inf' (line 1, column 12)");
  EXPECT_EQ(vehicle_error("wheelbase: -.Inf\n"),
            "vehicle.yaml: wheelbase: expected finite number, got '-.Inf' (line 1, column 12)");
  EXPECT_EQ(vehicle_error("wheelbase: .nan\n"),
            "vehicle.yaml: wheelbase: expected finite number, got '.nan' (line 1, column 12)");
  EXPECT_EQ(vehicle_error("wheelbase: nan\n"),
            "vehicle.yaml: wheelbase: expected finite number, got 'nan' (line 1, column 12)");
  EXPECT_EQ(vehicle_error("wheelbase: 1e999\n"),
            "vehicle.yaml: wheelbase: expected finite number, got '1e999' (line 1, column 12)");
}

TEST(Reader, NumberSpellings) {
  EXPECT_DOUBLE_EQ(parse_vehicle("wheelbase: +0.12\n", "v").wheelbase, 0.12);
  EXPECT_DOUBLE_EQ(parse_vehicle("wheelbase: 1.5e-1\n", "v").wheelbase, 0.15);
  EXPECT_DOUBLE_EQ(parse_vehicle("wheelbase: .1\n", "v").wheelbase, 0.1);
  EXPECT_DOUBLE_EQ(parse_vehicle("dimensions: {length: 1}\nwheelbase: 1\n", "v").wheelbase, 1.0);
  EXPECT_EQ(vehicle_error("limits: {max_steering_angle: 1e-400}\n"),
            "vehicle.yaml: limits.max_steering_angle: must be in (0, pi/2), got 0 "
            "(line 1, column 30)");
  EXPECT_EQ(vehicle_error("wheelbase: +-0.1\n"),
            "vehicle.yaml: wheelbase: expected number, got '+-0.1' (line 1, column 12)");
}

TEST(Reader, LongScalarsAreShortenedInMessages) {
  EXPECT_EQ(vehicle_error("wheelbase: abcdefghijklmnopqrstuvwxyzabcdefghijklmnopqrstuvwxyz\n"),
            "vehicle.yaml: wheelbase: expected number, got "
            "'abcdefghijklmnopqrstuvwxyzabcdefghijklmn...' (line 1, column 12)");
}

std::string fleet_error(std::string_view yaml) {
  return error_text([&] { parse_fleet(yaml, "fleet.yaml"); });
}

TEST(Reader, BadInteger) {
  EXPECT_EQ(fleet_error("name: f\nrobots:\n  - {id: abc, can: {interface: can0}}\n"),
            "fleet.yaml: robots[0].id: expected integer, got 'abc' (line 3, column 10)");
  EXPECT_EQ(fleet_error("name: f\nrobots:\n  - {id: 1.5, can: {interface: can0}}\n"),
            "fleet.yaml: robots[0].id: expected integer, got '1.5' (line 3, column 10)");
  EXPECT_EQ(fleet_error("name: f\nrobots:\n  - {id: \"2\", can: {interface: can0}}\n"),
            "fleet.yaml: robots[0].id: expected integer, got quoted string '2' "
            "(line 3, column 10)");
  EXPECT_EQ(fleet_error("name: f\nrobots:\n  - {id: [1], can: {interface: can0}}\n"),
            "fleet.yaml: robots[0].id: expected integer, got sequence (line 3, column 10)");
}

TEST(Reader, IntegerOutOfRange) {
  EXPECT_EQ(fleet_error("name: f\nrobots:\n  - {id: 4294967296, can: {interface: can0}}\n"),
            "fleet.yaml: robots[0].id: must be in [0, 4294967295], got 4294967296 "
            "(line 3, column 10)");
  EXPECT_EQ(
      fleet_error("name: f\nrobots:\n  - {id: 99999999999999999999, can: {interface: can0}}\n"),
      "fleet.yaml: robots[0].id: integer out of range, got '99999999999999999999' "
      "(line 3, column 10)");
  EXPECT_EQ(fleet_error("name: f\nrobots:\n  - {id: 1, can: {interface: c, traction_node: 300}}\n"),
            "fleet.yaml: robots[0].can.traction_node: must be in [1, 127], got 300 "
            "(line 3, column 48)");
}

TEST(Reader, StringTypeMismatch) {
  EXPECT_EQ(fleet_error("name: [a]\nrobots: []\n"),
            "fleet.yaml: name: expected string, got sequence (line 1, column 7)");
  EXPECT_EQ(fleet_error("name:\nrobots: []\n"),
            "fleet.yaml: name: expected string, got null (line 1, column 1)");
}

TEST(Reader, PlainScalarsAreStrings) {
  const FleetConfig fleet =
      parse_fleet("name: 42\nrobots:\n  - {id: 1, can: {interface: 7}}\n", "f");
  EXPECT_EQ(fleet.name, "42");
  EXPECT_EQ(fleet.robots.at(0).can.interface, "7");
}

constexpr std::string_view kScenarioWithLoop = R"(name: s
duration_s: 10
robots: [{id: 1, pose: [0, 0, 0]}]
route: {waypoints: [[0, 0], [1, 0]], speed: 0.5}
goal: {position: [1, 0]}
obstacles:
  dynamic:
    - {id: 1, radius: 0.1, waypoints: [[0, 1], [1, 1]], speed: 0.2, loop: LOOP}
)";

std::string with_loop(std::string_view value) {
  std::string yaml(kScenarioWithLoop);
  yaml.replace(yaml.find("LOOP"), 4, value);
  return yaml;
}

TEST(Reader, Booleans) {
  EXPECT_TRUE(parse_scenario(with_loop("true"), "s").dynamic_obstacles.at(0).loop);
  EXPECT_FALSE(parse_scenario(with_loop("false"), "s").dynamic_obstacles.at(0).loop);
  EXPECT_TRUE(parse_scenario(with_loop("True"), "s").dynamic_obstacles.at(0).loop);
  EXPECT_EQ(error_text([] { parse_scenario(with_loop("yes"), "s.yaml"); }),
            "s.yaml: obstacles.dynamic[0].loop: expected true or false, got 'yes' "
            "(line 8, column 75)");
  EXPECT_EQ(error_text([] { parse_scenario(with_loop("1"), "s.yaml"); }),
            "s.yaml: obstacles.dynamic[0].loop: expected true or false, got '1' "
            "(line 8, column 75)");
}

}  // namespace
}  // namespace react::config
