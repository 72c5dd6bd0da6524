#pragma once

#include "react/config/planner.hpp"
#include "react/config/vehicle.hpp"
#include "react/core/ids.hpp"
#include "react/planning/plan_publication.hpp"
#include "react/planning/planner.hpp"

// From the loaded planner.yaml and vehicle.yaml to the options of one robot's planner: the
// planning library does not read configuration, so this is where the two meet.
namespace react::config {

// Every planner.yaml key and the vehicle limits (v_max, a_max, kappa_max = tan(delta_max) / L)
// into RobotPlannerOptions, for robot `robot_id`. The safety check keeps d_thr_wmr / d_thr_obs
// and the same vehicle limits; keys planner.yaml does not have keep RobotPlannerOptions'
// defaults (penalty and dynamics margins, curvature epsilon, f_max, adjust_goal). Both configs
// are already validated, so this cannot fail.
planning::RobotPlannerOptions robot_planner_options(const PlannerConfig& planner,
                                                    const VehicleConfig& vehicle, RobotId robot_id);

// planner.yaml publication into PlanPublicationOptions (validated already, so this cannot fail).
planning::PlanPublicationOptions plan_publication_options(const PlannerConfig& planner);

}  // namespace react::config
