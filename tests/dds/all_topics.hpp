#pragma once

#include <atomic>
#include <cstdint>
#include <mutex>
#include <set>
#include <string>
#include <vector>

#include "react/dds/publisher.hpp"
#include "react/dds/subscriber.hpp"

// Publishers and subscribers of every topic, for the tests that exchange all message types
// between processes. Samples come from samples.hpp, so the receiver knows what to expect.
namespace react::test {

// The keyed topics carry samples of these robots.
inline const std::vector<RobotId> kPeerRobots = {1, 2, 3};

// What topics.hpp says of one topic, by name.
struct TopicNames {
  std::string name;       // "react/robot_state"
  std::string type_name;  // "react::msg::RobotState"
  bool keyed = false;     // by robot id
};

// Every topic of topics.hpp (dds::AllTopics).
std::vector<TopicNames> every_topic();

class AllTopicsPublisher {
 public:
  explicit AllTopicsPublisher(dds::Participant& participant);
  // Publishes round `round` (>= 1): formation `round`, one sample per robot and keyed topic
  // with seq `round`, obstacles `round` and the map stamped `round`.
  void publish_round(std::uint64_t round);

 private:
  dds::Publisher<dds::FormationTopic> formation_;
  dds::Publisher<dds::TrajectoryTopic> trajectory_;
  dds::Publisher<dds::RobotStateTopic> robot_state_;
  dds::Publisher<dds::ScanTopic> scan_;
  dds::Publisher<dds::ObstaclesTopic> obstacles_;
  dds::Publisher<dds::MapTopic> map_;
  dds::Publisher<dds::AgentStatusTopic> agent_status_;
};

// Subscribes to every topic and checks every accepted sample against the one samples.hpp
// makes for its key and sequence number.
class AllTopicsVerifier {
 public:
  explicit AllTopicsVerifier(dds::Participant& participant);

  // Topic names that received at least one sample equal to the expected one.
  std::set<std::string> verified() const;
  // Descriptions of samples that differed from the expected ones.
  std::vector<std::string> mismatches() const;
  bool complete() const { return verified().size() == 7; }

 private:
  template <class Topic>
  typename dds::Subscriber<Topic>::Options options_for();

  mutable std::mutex mutex_;
  std::set<std::string> verified_;
  std::vector<std::string> mismatches_;

  dds::Subscriber<dds::FormationTopic> formation_;
  dds::Subscriber<dds::TrajectoryTopic> trajectory_;
  dds::Subscriber<dds::RobotStateTopic> robot_state_;
  dds::Subscriber<dds::ScanTopic> scan_;
  dds::Subscriber<dds::ObstaclesTopic> obstacles_;
  dds::Subscriber<dds::MapTopic> map_;
  dds::Subscriber<dds::AgentStatusTopic> agent_status_;
};

}  // namespace react::test
