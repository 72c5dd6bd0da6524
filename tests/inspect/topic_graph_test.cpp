#include "react/inspect/topic_graph.hpp"

#include <gtest/gtest.h>

namespace react::inspect {
namespace {

// A GUID of participant `participant`, entity `entity`.
Guid guid(std::uint8_t participant, std::uint8_t entity) {
  Guid g{};
  g[0] = 0x01;
  g[11] = participant;
  g[15] = entity;
  return g;
}

TEST(TopicGraph, CountsEndpointsPerTopicWithTheirParticipants) {
  TopicGraph graph;
  graph.participant_seen(guid(1, 0xc1), "react_sim_bridge");
  graph.participant_seen(guid(2, 0xc1), "react_agent/1");
  const std::string state = "react::msg::RobotState";
  graph.endpoint_seen(guid(1, 1), EndpointKind::kWriter, "react/robot_state", state);
  graph.endpoint_seen(guid(2, 1), EndpointKind::kReader, "react/robot_state", state);
  graph.endpoint_seen(guid(2, 2), EndpointKind::kReader, "react/robot_state", state);
  graph.endpoint_seen(guid(2, 3), EndpointKind::kWriter, "react/trajectory",
                      "react::msg::Trajectory");

  const std::vector<TopicSummary> topics = graph.topics();
  ASSERT_EQ(topics.size(), 2U);
  EXPECT_EQ(topics[0].name, "react/robot_state");
  EXPECT_EQ(topics[0].types, std::set<std::string>{state});
  EXPECT_EQ(topics[0].writers, 1U);
  EXPECT_EQ(topics[0].readers, 2U);
  EXPECT_EQ(topics[0].writer_participants.at("react_sim_bridge"), 1U);
  EXPECT_EQ(topics[0].reader_participants.at("react_agent/1"), 2U);
  EXPECT_EQ(topics[1].name, "react/trajectory");
  EXPECT_EQ(graph.participant_count(), 2U);
  EXPECT_EQ(format_participants(graph.participant_names()),
            "participants: react_agent/1, react_sim_bridge");

  EXPECT_EQ(format_topics(topics),
            "react/robot_state [react::msg::RobotState] 1 writer, 2 readers\n"
            "  writers: react_sim_bridge\n"
            "  readers: react_agent/1 (x2)\n"
            "react/trajectory [react::msg::Trajectory] 1 writer, 0 readers\n"
            "  writers: react_agent/1");
}

TEST(TopicGraph, AnUnknownParticipantShowsItsGuidPrefix) {
  TopicGraph graph;
  graph.endpoint_seen(guid(9, 1), EndpointKind::kWriter, "rt/chatter", "std_msgs::msg::String");
  const std::vector<TopicSummary> topics = graph.topics();
  ASSERT_EQ(topics.size(), 1U);
  EXPECT_EQ(topics[0].writer_participants.begin()->first, "01.00.00.00.00.00.00.00.00.00.00.09");
  EXPECT_EQ(graph.participant_count(), 0U);
  EXPECT_EQ(format_participants(graph.participant_names()), "");
}

TEST(TopicGraph, ParticipantsWithoutEndpointsAreListedToo) {
  TopicGraph graph;
  graph.participant_seen(guid(1, 0xc1), "react_agent/1");
  graph.participant_seen(guid(2, 0xc1), "react_inspect");
  graph.participant_seen(guid(3, 0xc1), "react_inspect");
  graph.participant_seen(guid(4, 0xc1), "");
  EXPECT_TRUE(graph.topics().empty());
  EXPECT_EQ(format_participants(graph.participant_names()),
            "participants: 01.00.00.00.00.00.00.00.00.00.00.04, react_agent/1, react_inspect (x2)");
}

TEST(TopicGraph, RemovedEndpointsAndParticipantsDisappear) {
  TopicGraph graph;
  graph.participant_seen(guid(1, 0xc1), "a");
  graph.participant_seen(guid(2, 0xc1), "b");
  graph.endpoint_seen(guid(1, 1), EndpointKind::kWriter, "t", "T");
  graph.endpoint_seen(guid(1, 2), EndpointKind::kReader, "u", "U");
  graph.endpoint_seen(guid(2, 1), EndpointKind::kReader, "t", "T");

  graph.endpoint_gone(guid(2, 1));
  ASSERT_EQ(graph.topics().size(), 2U);
  EXPECT_EQ(graph.topics()[0].readers, 0U);

  graph.participant_gone(guid(1, 0xc1));
  EXPECT_TRUE(graph.topics().empty());
  EXPECT_EQ(graph.participant_count(), 1U);
}

TEST(TopicGraph, DifferentTypeNamesOnOneTopicAreFlagged) {
  TopicGraph graph;
  graph.endpoint_seen(guid(1, 1), EndpointKind::kWriter, "react/scan", "react::msg::LaserScan");
  graph.endpoint_seen(guid(2, 1), EndpointKind::kReader, "react/scan", "sensor_msgs::LaserScan");
  const std::vector<TopicSummary> topics = graph.topics();
  ASSERT_EQ(topics.size(), 1U);
  EXPECT_EQ(topics[0].types.size(), 2U);
  EXPECT_NE(format_topics(topics).find("type names differ"), std::string::npos);
  EXPECT_NE(format_topics(topics).find("react's type is react::msg::LaserScan"), std::string::npos)
      << format_topics(topics);
}

// list knows react's topics and their types (topics.hpp): another type on a react topic, or a
// topic that is not react's, is said so.
TEST(TopicGraph, ForeignTopicsAndForeignTypesOnReactTopicsAreMarked) {
  TopicGraph graph;
  graph.endpoint_seen(guid(1, 1), EndpointKind::kWriter, "rt/chatter", "std_msgs::msg::String");
  graph.endpoint_seen(guid(1, 2), EndpointKind::kWriter, "react/map", "nav_msgs::OccupancyGrid");
  graph.endpoint_seen(guid(1, 3), EndpointKind::kWriter, "react/scan", "react::msg::LaserScan");
  EXPECT_EQ(format_topics(graph.topics()),
            "react/map [nav_msgs::OccupancyGrid] 1 writer, 0 readers (react's type is "
            "react::msg::OccupancyGrid: the others do not match the fleet's endpoints)\n"
            "  writers: 01.00.00.00.00.00.00.00.00.00.00.01\n"
            "react/scan [react::msg::LaserScan] 1 writer, 0 readers\n"
            "  writers: 01.00.00.00.00.00.00.00.00.00.00.01\n"
            "rt/chatter [std_msgs::msg::String] 1 writer, 0 readers (not a react topic)\n"
            "  writers: 01.00.00.00.00.00.00.00.00.00.00.01");
}

// The discovery events of a participant (react/dds/discovery.hpp) drive the graph.
TEST(TopicGraph, AppliesDiscoveryEvents) {
  using Kind = dds::DiscoveryEvent::Kind;
  TopicGraph graph;
  graph.apply({Kind::kParticipantSeen, guid(1, 0xc1), "react_manager", "", ""});
  graph.apply({Kind::kWriterSeen, guid(1, 1), "", "react/formation", "react::msg::Formation"});
  graph.apply({Kind::kReaderSeen, guid(1, 2), "", "react/map", "react::msg::OccupancyGrid"});
  ASSERT_EQ(graph.topics().size(), 2U);
  EXPECT_EQ(graph.topics()[0].writer_participants.at("react_manager"), 1U);
  EXPECT_EQ(graph.topics()[1].readers, 1U);

  graph.apply({Kind::kReaderGone, guid(1, 2), "", "react/map", "react::msg::OccupancyGrid"});
  EXPECT_EQ(graph.topics().size(), 1U);
  graph.apply({Kind::kParticipantGone, guid(1, 0xc1), "react_manager", "", ""});
  EXPECT_TRUE(graph.topics().empty());
  EXPECT_EQ(graph.participant_count(), 0U);
}

}  // namespace
}  // namespace react::inspect
