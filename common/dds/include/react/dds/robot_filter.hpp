#pragma once

#include "react/core/ids.hpp"
#include "react/core/time.hpp"

namespace react::dds {

// Which samples of a per-robot topic (react/robot_state, react/scan) a subscriber wants: a DDS
// content filter (filter class kRobotFilterClass, registered on every Participant), which the
// writer evaluates for each reader where Fast DDS can (not across data sharing or multicast),
// so that a reader is not even sent what it would drop. This is what keeps N agents reading N
// robots' 100 Hz states from costing N^2 deliveries.
//
//  - `robot`'s samples always pass (0: no robot is special);
//  - another robot's sample passes if others_period is 0, never if it is < 0, and otherwise if
//    its stamp is at least others_period after the last one of that robot that passed for this
//    reader (a time-based filter; Fast DDS 2.9 does not implement TIME_BASED_FILTER).
struct RobotFilter {
  RobotId robot = 0;
  TimeNs others_period = 0;

  static RobotFilter only(RobotId id) { return {id, -1}; }
  static RobotFilter with_others_every(RobotId id, TimeNs period) { return {id, period}; }
};

// The filter class name and its one expression (parameters %0 = robot, %1 = others_period in
// ns), as other DDS participants would have to name them.
inline constexpr const char* kRobotFilterClass = "REACT_ROBOT";
inline constexpr const char* kRobotFilterExpression = "robot_id = %0; others every %1 ns";

}  // namespace react::dds
