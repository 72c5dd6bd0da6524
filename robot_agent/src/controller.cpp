#include "react/agent/controller.hpp"

#include <cstdarg>
#include <cstdio>
#include <utility>

namespace react::agent {

namespace {

__attribute__((format(printf, 1, 2))) std::string printed(const char* format, ...) {
  char text[160];
  std::va_list args;
  va_start(args, format);
  std::vsnprintf(text, sizeof text, format, args);
  va_end(args);
  return text;
}

}  // namespace

std::string describe_aeb(const vehicle::AebDecision& aeb, const ControlInputs& inputs) {
  if (!aeb.braking) return {};
  const vehicle::TimeToCollision& t = aeb.ttc;
  switch (t.kind) {
    case vehicle::ThreatKind::kNone:
      return "AEB: holding, no threat within the horizon";
    case vehicle::ThreatKind::kInvalidInput:
      return "AEB: invalid own state or options";
    case vehicle::ThreatKind::kScanPoint:
      if (t.index < inputs.scan_points.size()) {
        const Eigen::Vector2d& p = inputs.scan_points[t.index];
        return printed("AEB: scan point at (%.2f, %.2f), TTC %.2f s", p.x(), p.y(), t.ttc);
      }
      break;
    case vehicle::ThreatKind::kObstacle:
      if (t.index < inputs.obstacles.size()) {
        const TrackedObstacle& o = inputs.obstacles[t.index];
        return printed("AEB: obstacle %u at (%.2f, %.2f), TTC %.2f s", o.id, o.position.x(),
                       o.position.y(), t.ttc);
      }
      break;
    case vehicle::ThreatKind::kRobot:
      if (t.index < inputs.robots.size()) {
        return printed("AEB: robot %u, TTC %.2f s", inputs.robots[t.index].robot_id, t.ttc);
      }
      break;
  }
  return printed("AEB: %s, TTC %.2f s", std::string(vehicle::to_string(t.kind)).c_str(), t.ttc);
}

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
