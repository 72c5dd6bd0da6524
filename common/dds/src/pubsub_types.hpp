#pragma once

// Internal: the TopicDataType fastddsgen generated for each topic's IDL type (the CDR
// serialization the wire uses), for the endpoints and the sample files.

#include <react/msg/agent_statusPubSubTypes.h>
#include <react/msg/formationPubSubTypes.h>
#include <react/msg/mapPubSubTypes.h>
#include <react/msg/obstaclesPubSubTypes.h>
#include <react/msg/robot_statePubSubTypes.h>
#include <react/msg/scanPubSubTypes.h>
#include <react/msg/trajectoryPubSubTypes.h>

#include "react/dds/topics.hpp"

namespace react::dds {

template <class Topic>
struct PubSubTypeOf;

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

}  // namespace react::dds
