#include "react/agent/controller.hpp"

#include <utility>

namespace react::agent {

Result<Controller> Controller::create(const vehicle::VehicleOptions& vehicle,
                                      const vehicle::TrackingOptions& tracking,
                                      const vehicle::AebOptions& aeb) {
  Result<vehicle::TrackingController> controller =
      vehicle::TrackingController::create(vehicle, tracking);
  if (!controller.ok()) return Error{"controller: " + controller.error().message};
  Result<vehicle::EmergencyBrake> brake = vehicle::EmergencyBrake::create(vehicle, aeb);
  if (!brake.ok()) return Error{"controller: " + brake.error().message};
  Controller out(std::move(controller).value(), std::move(brake).value());
  out.no_driver_.ready = true;
  return out;
}

ControlOutput Controller::step(const ControlInputs& inputs) {
  ControlOutput out;
  if (inputs.trajectory != nullptr && !inputs.trajectory->pieces.empty()) {
    out.tracking = tracking_.update(inputs.state, *inputs.trajectory, inputs.now);
  } else {
    // Nothing to follow: stop, the steering where it is.
    out.tracking.command.speed = 0.0;
    out.tracking.command.steering = inputs.state.steering;
    out.tracking.status = vehicle::TrackingStatus::kInvalidReference;
  }
  vehicle::AebInputs perception;
  perception.now = inputs.now;
  perception.ego = inputs.state;
  perception.command = out.tracking.command;
  perception.scan_points = inputs.scan_points;
  perception.obstacles = inputs.obstacles;
  perception.obstacles_stamp = inputs.obstacles_stamp;
  perception.robots = inputs.robots;
  perception.self_id = inputs.self_id;
  out.aeb = aeb_.update(perception);
  out.command = supervisor_.update(out.aeb, inputs.driver != nullptr ? *inputs.driver : no_driver_);
  if (out.command.mode == AgentMode::kFollowing &&
      out.tracking.status != vehicle::TrackingStatus::kTracking) {
    out.command.mode = AgentMode::kIdle;  // stopped for want of a trajectory
  }
  return out;
}

}  // namespace react::agent
