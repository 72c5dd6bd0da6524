#include "react/inspect/commands.hpp"

#include <gtest/gtest.h>

#include "react/inspect/topics.hpp"

namespace react::inspect {
namespace {

TEST(CheckTopic, AcceptsEveryReactTopic) {
  for (const char* name : {"react/formation", "react/trajectory", "react/robot_state", "react/scan",
                           "react/obstacles", "react/map", "react/agent_status"}) {
    EXPECT_FALSE(check_topic(name, false).has_value()) << name;
  }
}

TEST(CheckTopic, AnUnknownTopicNamesTheValidOnes) {
  const std::optional<std::string> problem = check_topic("react/robotstate", false);
  ASSERT_TRUE(problem.has_value());
  EXPECT_EQ(*problem,
            "unknown topic 'react/robotstate' (one of: react/formation, react/trajectory, "
            "react/robot_state, react/scan, react/obstacles, react/map, react/agent_status)");
}

TEST(CheckTopic, AKeyNeedsAKeyedTopic) {
  EXPECT_FALSE(check_topic("react/trajectory", true).has_value());
  EXPECT_TRUE(check_topic("react/map", true).has_value());
  EXPECT_TRUE(is_keyed_topic("react/agent_status"));
  EXPECT_FALSE(is_keyed_topic("react/obstacles"));
  EXPECT_FALSE(is_keyed_topic("nonsense"));
}

TEST(FormatStatistics, CountsRejectionsPerReason) {
  dds::SubscriberStatistics stats;
  stats.accepted = 12;
  EXPECT_EQ(format_statistics("react/scan", stats, 3, 0),
            "react/scan: 12 accepted, 3 printed, 0 rejected");
  stats.rejected.by_reason[static_cast<std::size_t>(dds::RejectReason::kUnknownRobot)] = 2;
  stats.rejected.by_reason[static_cast<std::size_t>(dds::RejectReason::kNonFinite)] = 1;
  stats.samples_lost = 4;
  EXPECT_EQ(format_statistics("react/scan", stats, std::nullopt, 5),
            "react/scan: 12 accepted, 3 rejected (non-finite number: 1, unknown robot id: 2), "
            "4 lost, 5 dropped (output too slow)");
}

}  // namespace
}  // namespace react::inspect
