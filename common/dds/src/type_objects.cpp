#include "type_objects.hpp"

#include <react/msg/agent_status.h>
#include <react/msg/agent_statusTypeObject.h>
#include <react/msg/common.h>
#include <react/msg/commonTypeObject.h>
#include <react/msg/formation.h>
#include <react/msg/formationTypeObject.h>
#include <react/msg/map.h>
#include <react/msg/mapTypeObject.h>
#include <react/msg/obstacles.h>
#include <react/msg/obstaclesTypeObject.h>
#include <react/msg/robot_state.h>
#include <react/msg/robot_stateTypeObject.h>
#include <react/msg/scan.h>
#include <react/msg/scanTypeObject.h>
#include <react/msg/trajectory.h>
#include <react/msg/trajectoryTypeObject.h>

#include <mutex>

namespace react::dds {

void register_type_objects() {
  static std::once_flag once;
  std::call_once(once, [] {
    registercommonTypes();
    registerformationTypes();
    registertrajectoryTypes();
    registerrobot_stateTypes();
    registerscanTypes();
    registerobstaclesTypes();
    registermapTypes();
    registeragent_statusTypes();
  });
}

}  // namespace react::dds
