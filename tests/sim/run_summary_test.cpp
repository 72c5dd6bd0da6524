#include "react/sim/run_summary.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

namespace react::sim {
namespace {

TEST(RunSummaryTest, JsonHasTheIssueKeysAndTheCollisionEvents) {
  RunSummary r;
  r.collisions = 1;
  r.min_robot_distance = MetricsSummary::kNone;  // one robot: no pair
  CollisionEvent event;
  event.stamp = 12'500'000'000LL;
  event.robot = 5;
  event.with = CollisionEvent::With::kDynamicObstacle;
  event.other = 1;
  event.position = Eigen::Vector2d(7.0, 1.9);
  r.collision_events.push_back(report(event, 2'000'000'000LL));

  const nlohmann::json j = nlohmann::json::parse(to_json(r));
  for (const char* key :
       {"max_formation_error", "mean_formation_error", "min_robot_distance",
        "min_obstacle_clearance", "collisions", "goal_reached", "time_to_goal_s",
        "formation_changes", "column_changes", "assignment_conflicts", "aeb_triggers", "plan_ms"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_TRUE(j["min_robot_distance"].is_null());
  ASSERT_EQ(j["collision_events"].size(), 1U);
  EXPECT_DOUBLE_EQ(j["collision_events"][0]["t_s"].get<double>(), 10.5);
  EXPECT_EQ(j["collision_events"][0]["what"], "robot 5 and dynamic obstacle 1");
  EXPECT_DOUBLE_EQ(j["collision_events"][0]["position"][0].get<double>(), 7.0);
  EXPECT_DOUBLE_EQ(j["collision_events"][0]["position"][1].get<double>(), 1.9);

  const std::string text = to_text(r, "transition");
  EXPECT_NE(text.find("at 10.50 s: robot 5 and dynamic obstacle 1 at (7.00, 1.90)"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("goal reached           no at 0.000 s"), std::string::npos) << text;
}

TEST(RunSummaryTest, RobotsOffSlotAreThoseBeyondTheTolerance) {
  // The centre drives from (0, 0) along +x at 0.5 m/s from t = 0: at 4 s it is at (2, 0).
  Formation f;
  f.id = 3;
  f.slots = {{1, {0.3, 0.0}}, {2, {-0.3, 0.6}}, {3, {0.0, -0.6}}};
  f.reference_path = {{0.0, 0.0}, {10.0, 0.0}};
  f.reference_speed = 0.5;
  auto formation = formation::MovingFormation::create(f);
  ASSERT_TRUE(formation.ok()) << formation.error().message;
  const auto state = [](RobotId id, double x, double y) {
    RobotState s;
    s.robot_id = id;
    s.pose.position = Eigen::Vector2d(x, y);
    return s;
  };
  // Robot 1 on its slot, robot 2 0.5 m behind its slot, robot 3 0.2 m beside it (within the
  // tolerance), robot 9 without a slot.
  const std::vector<RobotState> robots = {state(1, 2.3, 0.0), state(2, 1.2, 0.6),
                                          state(3, 2.0, -0.4), state(9, 0.0, 0.0)};
  const std::vector<RobotOffSlot> off = robots_off_slot(*formation, from_seconds(4.0), robots, 0.3);
  ASSERT_EQ(off.size(), 1U);
  EXPECT_EQ(off[0].robot, 2U);
  EXPECT_TRUE(off[0].slot.isApprox(Eigen::Vector2d(1.7, 0.6)));
  EXPECT_NEAR(off[0].distance, 0.5, 1e-9);

  RunSummary r;
  r.robots_off_slot = off;
  const nlohmann::json j = nlohmann::json::parse(to_json(r));
  ASSERT_EQ(j["robots_off_slot"].size(), 1U);
  EXPECT_EQ(j["robots_off_slot"][0]["robot"], 2);
  EXPECT_NEAR(j["robots_off_slot"][0]["distance"].get<double>(), 0.5, 1e-9);
  EXPECT_NE(to_text(r, "x").find("robot 2 at (1.20, 0.60), 0.50 m from its slot at (1.70, 0.60)"),
            std::string::npos)
      << to_text(r, "x");
}

}  // namespace
}  // namespace react::sim
