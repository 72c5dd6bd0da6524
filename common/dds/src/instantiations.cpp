// Instantiates Publisher and Subscriber for every topic of topics.hpp, binding each to the
// TopicDataType fastddsgen generated for its IDL type (pubsub_types.hpp).

#include "endpoints.hpp"

namespace react::dds {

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
