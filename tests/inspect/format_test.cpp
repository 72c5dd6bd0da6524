#include "react/inspect/format.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "samples.hpp"

namespace react::inspect {
namespace {

using json = nlohmann::ordered_json;

json vec(double x, double y) { return json::array({x, y}); }

TEST(FormatStamp, ShowsSecondsWithAllNanosecondDigits) {
  EXPECT_EQ(format_stamp(0), "0.000000000");
  EXPECT_EQ(format_stamp(1'500'000'001), "1.500000001");
  EXPECT_EQ(format_stamp(-5), "-0.000000005");
  EXPECT_EQ(format_stamp(std::numeric_limits<TimeNs>::min()), "-9223372036.854775808");
}

TEST(RobotStateJson, CarriesEveryFieldUnderItsDomainName) {
  const RobotState state = test::make_robot_state(3, 7);
  const json j = to_json(state);
  EXPECT_EQ(j["robot_id"], 3);
  EXPECT_EQ(j["seq"], 7);
  EXPECT_EQ(j["stamp"], state.stamp);
  EXPECT_EQ(j["pose"]["position"], vec(state.pose.position.x(), state.pose.position.y()));
  EXPECT_EQ(j["pose"]["heading"], state.pose.heading);
  EXPECT_EQ(j["speed"], state.speed);
  EXPECT_EQ(j["acceleration"], state.acceleration);
  EXPECT_EQ(j["steering"], state.steering);
  EXPECT_EQ(j.size(), 7U);
  // Printed and parsed back, the numbers are exactly the published ones.
  EXPECT_EQ(json::parse(j.dump()), j);
}

TEST(RobotStateText, IsOneReadableLine) {
  RobotState state = test::make_robot_state(2, 5);
  state.stamp = 1'700'000'000'123'456'789;
  EXPECT_EQ(to_text(state),
            "robot 2 seq 5 stamp 1700000000.123456789 position (2.050, 1.000) heading 0.200 "
            "speed 0.300 acceleration -0.100 steering 0.040");
}

TEST(TrajectoryJson, SummarisesPiecesByCountDurationsAndStartTime) {
  const PlannedTrajectory trajectory = test::make_trajectory(2, 9);
  const json j = to_json(trajectory);
  EXPECT_EQ(j["robot_id"], 2);
  EXPECT_EQ(j["seq"], 9);
  EXPECT_EQ(j["start_time"], trajectory.start_time);
  EXPECT_EQ(j["end_time"], trajectory.end_time());
  EXPECT_EQ(j["formation_id"], 2);
  ASSERT_EQ(j["pieces"]["size"], 8);
  ASSERT_EQ(j["pieces"]["durations"].size(), 8U);
  for (std::size_t i = 0; i < 8; ++i) {
    EXPECT_EQ(j["pieces"]["durations"][i], trajectory.pieces[i].duration);
  }
  EXPECT_DOUBLE_EQ(j["pieces"]["total_duration"].get<double>(), trajectory.total_duration());
  const Eigen::Vector2d start = trajectory.position_at(trajectory.start_time);
  EXPECT_EQ(j["start_position"], vec(start.x(), start.y()));
  EXPECT_EQ(j.dump().find("coefficients"), std::string::npos);
}

TEST(TrajectoryText, ShowsPiecesDurationsAndEnds) {
  const PlannedTrajectory trajectory = test::make_trajectory(2, 9);
  const std::string text = to_text(trajectory);
  EXPECT_EQ(text.rfind("robot 2 seq 9 stamp 0.450000000 formation 2 start 0.451000000 pieces 8 "
                       "[0.400 0.410 0.420 0.430 0.440 0.450 0.460 0.470] total 3.480 s from (",
                       0),
            0U)
      << text;
}

TEST(TrajectoryJson, WithoutPiecesHasNoPositions) {
  PlannedTrajectory trajectory;
  const json j = to_json(trajectory);
  EXPECT_EQ(j["pieces"]["size"], 0);
  EXPECT_FALSE(j.contains("start_position"));
  EXPECT_FALSE(to_text(trajectory).empty());
}

TEST(ScanJson, SummarisesRangesOverReturnsOnly) {
  LaserScan scan = test::make_scan(1, 4);
  scan.ranges = {2.0F, std::numeric_limits<float>::infinity(), 0.5F, 7.25F};
  const json j = to_json(scan);
  EXPECT_EQ(j["ranges"]["size"], 4);
  EXPECT_EQ(j["ranges"]["returns"], 3);
  EXPECT_EQ(j["ranges"]["min"], 0.5);
  EXPECT_EQ(j["ranges"]["max"], 7.25);
  EXPECT_EQ(j["range_max"], scan.range_max);
  EXPECT_NE(to_text(scan).find("ranges 4 returns 3 min 0.500 max 7.250"), std::string::npos)
      << to_text(scan);
}

TEST(ScanJson, WithoutAnyReturnMinAndMaxAreNull) {
  LaserScan scan = test::make_scan(1, 4);
  scan.ranges.assign(10, std::numeric_limits<float>::infinity());
  const json j = to_json(scan);
  EXPECT_EQ(j["ranges"]["returns"], 0);
  EXPECT_TRUE(j["ranges"]["min"].is_null());
  EXPECT_TRUE(j["ranges"]["max"].is_null());
}

TEST(MapJson, CountsCellsInsteadOfListingThem) {
  const OccupancyGrid map = test::make_map(11);
  const json j = to_json(map);
  EXPECT_EQ(j["map_id"], 1);
  EXPECT_EQ(j["stamp"], 11);
  EXPECT_EQ(j["width"], 180);
  EXPECT_EQ(j["height"], 100);
  EXPECT_EQ(j["resolution"], 0.05);
  const json& cells = j["cells"];
  ASSERT_TRUE(cells.is_object());
  EXPECT_EQ(cells["size"], 18000);
  const std::size_t walls = 2 * 180 + 2 * 98;
  EXPECT_EQ(cells["occupied"], walls);
  EXPECT_EQ(cells["unknown"], 1);
  EXPECT_EQ(cells["free"], 18000 - walls - 1);
  EXPECT_EQ(cells["intermediate"], 0);
  EXPECT_LT(j.dump().size(), 500U);
}

TEST(FormationJson, ListsSlotsAndSummarisesPaths) {
  const Formation formation = test::make_formation(4);
  const json j = to_json(formation);
  EXPECT_EQ(j["id"], 4);
  EXPECT_EQ(j["columns"], 3);
  ASSERT_EQ(j["slots"].size(), 7U);
  EXPECT_EQ(j["slots"][1]["robot_id"], 2);
  EXPECT_EQ(j["slots"][1]["offset"],
            vec(formation.slots[1].offset.x(), formation.slots[1].offset.y()));
  EXPECT_EQ(j["reference_path"]["size"], 3);
  EXPECT_EQ(j["reference_path"]["first"], vec(0.5, 2.5));
  EXPECT_EQ(j["reference_path"]["last"], vec(8.5, 2.5));
  const double length = (formation.reference_path[1] - formation.reference_path[0]).norm() +
                        (formation.reference_path[2] - formation.reference_path[1]).norm();
  EXPECT_DOUBLE_EQ(j["reference_path"]["length"].get<double>(), length);
  EXPECT_EQ(j["seed_paths"]["size"], 7);
  EXPECT_EQ(j["seed_paths"]["waypoints"], 5);
  EXPECT_EQ(j["seed_step"], 0.25);
}

TEST(ObstaclesJson, ListsEveryObstacle) {
  const json j = to_json(test::make_obstacles(3));
  ASSERT_EQ(j["obstacles"].size(), 3U);
  EXPECT_EQ(j["obstacles"][2]["id"], 3);
  EXPECT_EQ(j["obstacles"][2]["velocity"], vec(0.2, 0.0));
  EXPECT_EQ(j["obstacles"][2]["radius"], 0.11);
}

TEST(AgentStatusJson, NamesTheModeAndTheFaults) {
  AgentStatus status = test::make_agent_status(5, 1);
  status.faults = kFaultDrive | kFaultStateStale;
  const json j = to_json(status);
  EXPECT_EQ(j["mode"], "following");
  EXPECT_EQ(j["faults"], kFaultDrive | kFaultStateStale);
  EXPECT_EQ(j["fault_names"], json::array({"drive", "state_stale"}));
  EXPECT_EQ(j["detail"], "robot 5 following");
  EXPECT_NE(to_text(status).find("faults drive,state_stale"), std::string::npos);
}

TEST(AgentStatusText, EscapesTheDetailAndSurvivesInvalidUtf8) {
  AgentStatus status = test::make_agent_status(5, 2);
  status.detail = "two\nlines \xff";
  const std::string text = to_text(status);
  EXPECT_NE(text.find(R"(detail "two\nlines )"), std::string::npos) << text;
  const std::string line = dump_line(to_json(status));
  EXPECT_EQ(line.find('\n'), std::string::npos);
  EXPECT_EQ(json::parse(line)["robot_id"], 5);
}

TEST(FaultNames, ShowsUnnamedBitsInHex) {
  EXPECT_TRUE(fault_names(0).empty());
  EXPECT_EQ(fault_names(kFaultCanBusOff | (1U << 8)),
            (std::vector<std::string>{"can_bus_off", "0x100"}));
}

// echo prints one sample per line, whatever the message.
TEST(EverySample, IsOneLineOfTextAndOfJson) {
  const auto check = [](const auto& sample) {
    EXPECT_EQ(to_text(sample).find('\n'), std::string::npos) << to_text(sample);
    EXPECT_EQ(dump_line(to_json(sample)).find('\n'), std::string::npos);
  };
  check(test::make_formation(1));
  check(test::make_trajectory(1, 1));
  check(test::make_robot_state(1, 1));
  check(test::make_scan(1, 1));
  check(test::make_obstacles(1));
  check(test::make_map(1));
  AgentStatus status = test::make_agent_status(1, 1);
  status.detail = "two\nlines";
  check(status);
}

}  // namespace
}  // namespace react::inspect
