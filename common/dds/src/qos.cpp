#include "react/dds/fastdds_qos.hpp"

namespace react::dds {
namespace {

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::Duration_t;

Duration_t to_duration(std::chrono::milliseconds ms) {
  const auto count = ms.count();
  return Duration_t(static_cast<std::int32_t>(count / 1000),
                    static_cast<std::uint32_t>((count % 1000) * 1'000'000));
}

// The QoS policies writers and readers share; both QoS classes offer the same accessors.
template <class Qos>
void apply_common(const TopicQos& topic, Qos& qos) {
  qos.reliability().kind = topic.reliability == Reliability::kReliable
                               ? fdds::RELIABLE_RELIABILITY_QOS
                               : fdds::BEST_EFFORT_RELIABILITY_QOS;
  qos.durability().kind = topic.durability == Durability::kTransientLocal
                              ? fdds::TRANSIENT_LOCAL_DURABILITY_QOS
                              : fdds::VOLATILE_DURABILITY_QOS;
  qos.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
  qos.history().depth = topic.history_depth;
  if (topic.deadline) qos.deadline().period = to_duration(*topic.deadline);
  if (topic.liveliness_lease) {
    // Manual by topic: every write asserts the writer's liveliness, and nothing else does. The
    // automatic kind asserts it with messages of the participant's liveliness protocol (WLP, a
    // reliable builtin writer matched with every other participant) several times per lease:
    // O(N^2) datagrams a second for N agents (react_bench system --robots 20: 150 % CPU in all
    // at a quarter of the lease, 135-140 % at nine tenths, 2026-12-18).
    qos.liveliness().kind = fdds::MANUAL_BY_TOPIC_LIVELINESS_QOS;
    qos.liveliness().lease_duration = to_duration(*topic.liveliness_lease);
  }
  // One instance per robot on keyed topics (Fast DDS's default allows only 10).
  qos.resource_limits().max_instances = static_cast<std::int32_t>(kMaxRobots);
  qos.resource_limits().max_samples_per_instance = topic.history_depth;
  qos.resource_limits().max_samples = static_cast<std::int32_t>(kMaxRobots) * topic.history_depth;
  if (topic.large_samples) {
    qos.endpoint().history_memory_policy = eprosima::fastrtps::rtps::DYNAMIC_REUSABLE_MEMORY_MODE;
  }
}

}  // namespace

fdds::DataWriterQos writer_qos(const TopicQos& topic) {
  fdds::DataWriterQos qos = fdds::DATAWRITER_QOS_DEFAULT;
  apply_common(topic, qos);
  if (topic.large_samples) qos.publish_mode().kind = fdds::ASYNCHRONOUS_PUBLISH_MODE;
  // Writer-side content filtering (RobotFilter) for every robot's agent and a few tools; beyond
  // this many filtered readers the readers filter themselves (Fast DDS's default is 32).
  qos.writer_resource_limits().reader_filters_allocation =
      eprosima::fastrtps::ResourceLimitedContainerConfig(0, 2 * kMaxRobots, 1);
  return qos;
}

fdds::DataReaderQos reader_qos(const TopicQos& topic) {
  fdds::DataReaderQos qos = fdds::DATAREADER_QOS_DEFAULT;
  apply_common(topic, qos);
  return qos;
}

}  // namespace react::dds
