#include "react/dds/validation.hpp"

#include <gtest/gtest.h>

#include "react/dds/participant.hpp"

namespace react::dds {
namespace {

TEST(SequenceGate, AcceptsOnlyIncreasingSequencePerKeyAndWriter) {
  SequenceGate gate;
  const WriterId a{1};
  EXPECT_TRUE(gate.accept(1, a, 5));
  EXPECT_FALSE(gate.accept(1, a, 5)) << "a duplicate";
  EXPECT_FALSE(gate.accept(1, a, 4)) << "older";
  EXPECT_TRUE(gate.accept(1, a, 6));
  EXPECT_TRUE(gate.accept(2, a, 1)) << "another key has its own sequence";
  EXPECT_EQ(gate.last(1), 6U);
  EXPECT_FALSE(gate.last(3).has_value());
}

TEST(SequenceGate, ARestartedWriterStartsAfresh) {
  SequenceGate gate;
  const WriterId before{1};
  const WriterId after_restart{2};
  EXPECT_TRUE(gate.accept(1, before, 500));
  EXPECT_TRUE(gate.accept(1, after_restart, 1));
  EXPECT_TRUE(gate.accept(1, after_restart, 2));
  EXPECT_FALSE(gate.accept(1, after_restart, 2));
}

TEST(SequenceGate, KeepsASequencePerWriterWhileWritersOverlap) {
  SequenceGate gate;
  const WriterId old_process{1};
  const WriterId new_process{2};
  EXPECT_TRUE(gate.accept(1, old_process, 5));
  EXPECT_TRUE(gate.accept(1, new_process, 3));
  EXPECT_FALSE(gate.accept(1, old_process, 4)) << "older than the old writer's last";
  EXPECT_TRUE(gate.accept(1, old_process, 6));
  EXPECT_FALSE(gate.accept(1, new_process, 3));
  EXPECT_EQ(gate.last(1), 6U);
}

TEST(RobotRoster, KnowsItsRobots) {
  const RobotRoster fleet{1, 2, 3};
  EXPECT_TRUE(fleet.contains(2));
  EXPECT_FALSE(fleet.contains(4));
  EXPECT_FALSE(fleet.accepts_any());
  EXPECT_TRUE(RobotRoster::any().contains(4000));
}

TEST(RejectionCounts, SumsReasons) {
  RejectionCounts counts;
  counts.by_reason[0] = 2;
  counts.by_reason[7] = 3;
  EXPECT_EQ(counts.total(), 5U);
  EXPECT_EQ(counts[RejectReason::kOutOfOrder], 3U);
}

TEST(DomainId, ConfiguredBeatsEnvironmentBeatsZero) {
  EXPECT_EQ(resolve_domain_id(7, "12"), 7);
  EXPECT_EQ(resolve_domain_id(std::nullopt, "12"), 12);
  EXPECT_EQ(resolve_domain_id(std::nullopt, nullptr), 0);
  EXPECT_EQ(resolve_domain_id(std::nullopt, ""), 0);
}

TEST(DomainId, InvalidValuesAreClearErrors) {
  EXPECT_THROW(resolve_domain_id(233, nullptr), DdsError);
  EXPECT_THROW(resolve_domain_id(-1, nullptr), DdsError);
  try {
    resolve_domain_id(std::nullopt, "4x");
    FAIL() << "accepted '4x'";
  } catch (const DdsError& error) {
    EXPECT_STREQ(error.what(), "REACT_DOMAIN_ID: must be an integer in 0..232, got '4x'");
  }
  EXPECT_THROW(resolve_domain_id(std::nullopt, "300"), DdsError);
}

// The robot an agent's DDS Security identity stands for (deploy/security: agentN).
TEST(RobotOfIdentity, OnlyAnAgentsIdentityHasARobot) {
  EXPECT_EQ(robot_of_identity("agent3"), RobotId{3});
  EXPECT_EQ(robot_of_identity("agent12"), RobotId{12});
  EXPECT_FALSE(robot_of_identity("agent"));
  EXPECT_FALSE(robot_of_identity("agent03"));
  EXPECT_FALSE(robot_of_identity("agent3x"));
  EXPECT_FALSE(robot_of_identity("manager"));
  EXPECT_FALSE(robot_of_identity("sim_bridge"));
  EXPECT_FALSE(robot_of_identity(""));
}

}  // namespace
}  // namespace react::dds
