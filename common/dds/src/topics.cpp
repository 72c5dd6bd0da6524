#include "react/dds/topics.hpp"

// The QoS table of DESIGN.md "Topics". Deadlines and leases are a few periods of the writer's
// loop so that one late sample on a loaded machine is not an event, a stalled writer is.
namespace react::dds {

using std::chrono::milliseconds;

TopicQos FormationTopic::qos() {
  TopicQos qos;
  qos.reliability = Reliability::kReliable;
  qos.durability = Durability::kTransientLocal;  // late joiners get the current formation
  qos.large_samples = true;                      // seed paths of up to 256 robots
  return qos;
}

TopicQos TrajectoryTopic::qos() {
  TopicQos qos;                      // best-effort: a newer plan replaces a lost one 50 ms later
  qos.deadline = milliseconds(200);  // four planning cycles at 20 Hz
  qos.liveliness_lease = milliseconds(1000);  // a dead agent's plan becomes stale
  return qos;
}

TopicQos RobotStateTopic::qos() { return TopicQos{}; }  // best-effort, keep-last 1

TopicQos ScanTopic::qos() { return TopicQos{}; }

TopicQos ObstaclesTopic::qos() { return TopicQos{}; }

TopicQos MapTopic::qos() {
  TopicQos qos;
  qos.reliability = Reliability::kReliable;
  qos.durability = Durability::kTransientLocal;
  qos.large_samples = true;  // up to 2048 x 2048 cells
  return qos;
}

TopicQos AgentStatusTopic::qos() {
  TopicQos qos;
  qos.reliability = Reliability::kReliable;
  qos.liveliness_lease = milliseconds(2000);
  return qos;
}

}  // namespace react::dds
