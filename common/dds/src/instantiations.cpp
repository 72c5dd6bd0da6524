// Instantiates Publisher and Subscriber for every topic of topics.hpp, binding each to the
// TopicDataType fastddsgen generated for its IDL type.

#include <react/msg/agent_statusPubSubTypes.h>
#include <react/msg/formationPubSubTypes.h>
#include <react/msg/mapPubSubTypes.h>
#include <react/msg/obstaclesPubSubTypes.h>
#include <react/msg/robot_statePubSubTypes.h>
#include <react/msg/scanPubSubTypes.h>
#include <react/msg/trajectoryPubSubTypes.h>

#include "endpoints.hpp"

namespace react::dds {

template <>
struct PubSubTypeOf<FormationTopic> {
  using type = msg::FormationPubSubType;
};
template <>
struct PubSubTypeOf<TrajectoryTopic> {
  using type = msg::TrajectoryPubSubType;
};
template <>
struct PubSubTypeOf<RobotStateTopic> {
  using type = msg::RobotStatePubSubType;
};
template <>
struct PubSubTypeOf<ScanTopic> {
  using type = msg::LaserScanPubSubType;
};
template <>
struct PubSubTypeOf<ObstaclesTopic> {
  using type = msg::TrackedObstaclesPubSubType;
};
template <>
struct PubSubTypeOf<MapTopic> {
  using type = msg::OccupancyGridPubSubType;
};
template <>
struct PubSubTypeOf<AgentStatusTopic> {
  using type = msg::AgentStatusPubSubType;
};

#define REACT_DDS_INSTANTIATE(TOPIC) \
  template class Publisher<TOPIC>;   \
  template class Subscriber<TOPIC>;

REACT_DDS_INSTANTIATE(FormationTopic)
REACT_DDS_INSTANTIATE(TrajectoryTopic)
REACT_DDS_INSTANTIATE(RobotStateTopic)
REACT_DDS_INSTANTIATE(ScanTopic)
REACT_DDS_INSTANTIATE(ObstaclesTopic)
REACT_DDS_INSTANTIATE(MapTopic)
REACT_DDS_INSTANTIATE(AgentStatusTopic)

#undef REACT_DDS_INSTANTIATE

}  // namespace react::dds
