#include "react/config/system.hpp"

#include <gtest/gtest.h>

#include "test_support.hpp"

namespace react::config {
namespace {

using testing::config_dir;
using testing::data_file;
using testing::error_text;

// A react.yaml naming the example files by absolute path (parse_* resolves against the current
// directory, which the test does not control), followed by `dds`.
std::string system_yaml(std::string_view dds) {
  return "fleet_file: " + (config_dir() / "fleet.yaml").string() +
         "\nvehicle_file: " + (config_dir() / "vehicle.yaml").string() +
         "\nplanner_file: " + (config_dir() / "planner.yaml").string() + "\n" + std::string(dds);
}

std::string system_error(std::string_view dds) {
  return error_text([&] { parse_system(system_yaml(dds), "react.yaml"); });
}

TEST(System, LoadsTheNamedFilesRelativeToReactYaml) {
  const SystemConfig system = load_system(config_dir() / "react.yaml");
  EXPECT_EQ(system.fleet_file, config_dir() / "fleet.yaml");
  EXPECT_EQ(system.vehicle_file, config_dir() / "vehicle.yaml");
  EXPECT_EQ(system.planner_file, config_dir() / "planner.yaml");
  EXPECT_EQ(system.fleet.source, (config_dir() / "fleet.yaml").string());
  EXPECT_EQ(system.fleet.robots.size(), 7U);
  EXPECT_EQ(system.vehicle, load_vehicle(config_dir() / "vehicle.yaml"));
  EXPECT_EQ(system.planner, load_planner(config_dir() / "planner.yaml"));
  ASSERT_TRUE(system.dds.profiles_file.has_value());
  EXPECT_EQ(*system.dds.profiles_file, config_dir() / "dds" / "udp_only.xml");
  EXPECT_EQ(system.dds.participant_profile, "react_participant");
  EXPECT_FALSE(system.dds.domain_id.has_value());
}

TEST(System, DdsDefaults) {
  const SystemConfig system = parse_system(system_yaml(""), "react.yaml");
  EXPECT_EQ(system.source, "react.yaml");
  EXPECT_FALSE(system.dds.domain_id.has_value());
  EXPECT_FALSE(system.dds.profiles_file.has_value());
  EXPECT_EQ(system.dds.participant_profile, "react_participant");
}

TEST(System, DomainId) {
  EXPECT_EQ(parse_system(system_yaml("dds: {domain_id: 0}\n"), "r").dds.domain_id, 0);
  EXPECT_EQ(parse_system(system_yaml("dds: {domain_id: 232}\n"), "r").dds.domain_id, 232);
  EXPECT_EQ(system_error("dds: {domain_id: 233}\n"),
            "react.yaml: dds.domain_id: must be in [0, 232], got 233 (line 4, column 18)");
  EXPECT_EQ(system_error("dds: {domain_id: -1}\n"),
            "react.yaml: dds.domain_id: must be in [0, 232], got -1 (line 4, column 18)");
  EXPECT_EQ(system_error("dds: {domain_id: seven}\n"),
            "react.yaml: dds.domain_id: expected integer, got 'seven' (line 4, column 18)");
}

TEST(System, ParticipantProfile) {
  EXPECT_EQ(
      parse_system(system_yaml("dds: {participant_profile: p}\n"), "r").dds.participant_profile,
      "p");
  EXPECT_EQ(system_error("dds: {participant_profile: ''}\n"),
            "react.yaml: dds.participant_profile: must not be empty (line 4, column 28)");
}

TEST(System, ProfilesFileMustExist) {
  EXPECT_EQ(system_error("dds: {profiles_file: nowhere/profiles.xml}\n"),
            "react.yaml: dds.profiles_file: file does not exist: nowhere/profiles.xml "
            "(line 4, column 22)");
}

// dds.security: a directory that exists (deploy/security/make_security.sh's output).
TEST(System, SecurityIsAnExistingDirectory) {
  EXPECT_FALSE(parse_system(system_yaml(""), "r").dds.security.has_value());
  const SystemConfig system =
      parse_system(system_yaml("dds: {security: " + config_dir().string() + "}\n"), "r");
  ASSERT_TRUE(system.dds.security.has_value());
  EXPECT_EQ(*system.dds.security, config_dir());
  EXPECT_EQ(system_error("dds: {security: nowhere/security}\n"),
            "react.yaml: dds.security: directory does not exist: nowhere/security "
            "(line 4, column 17)");
  const std::string file = (config_dir() / "fleet.yaml").string();
  EXPECT_EQ(system_error("dds: {security: " + file + "}\n"),
            "react.yaml: dds.security: not a directory: " + file + " (line 4, column 17)");
}

TEST(System, UnknownKey) {
  EXPECT_EQ(system_error("dds: {domain: 3}\n"),
            "react.yaml: dds.domain: unknown key (expected one of: domain_id, profiles_file, "
            "participant_profile, security) (line 4, column 7)");
  EXPECT_EQ(system_error("scenario_file: x.yaml\n"),
            "react.yaml: scenario_file: unknown key (expected one of: fleet_file, vehicle_file, "
            "planner_file, dds) (line 4, column 1)");
}

TEST(System, NamedFileMissing) {
  EXPECT_EQ(error_text([] { load_system(data_file("react_missing_fleet.yaml")); }),
            data_file("react_missing_fleet.yaml") + ": fleet_file: file does not exist: " +
                data_file("no_such_fleet.yaml") + " (line 2, column 13)");
  EXPECT_EQ(error_text([] { parse_system("vehicle_file: v.yaml\n", "react.yaml"); }),
            "react.yaml: fleet_file: missing required key (line 1, column 1)");
}

TEST(System, AnErrorInANamedFileNamesThatFile) {
  EXPECT_EQ(error_text([] { load_system(data_file("react_bad_vehicle.yaml")); }),
            data_file("bad_vehicle.yaml") + ": wheelbase: must be > 0, got 0 (line 2, column 12)");
}

}  // namespace
}  // namespace react::config
