#include "react/agent/drive_supervisor.hpp"

#include <cmath>
#include <utility>

namespace react::agent {

double braking_deceleration(const canopen::DriverStatus& driver,
                            const canopen::Cia402DriverOptions& options) {
  const canopen::DriveState traction = driver.traction.state;
  return traction == canopen::DriveState::kQuickStopActive ||
                 traction == canopen::DriveState::kFaultReactionActive
             ? options.quick_stop_deceleration
             : options.max_acceleration;
}

std::uint32_t agent_faults(std::uint32_t driver_faults) {
  namespace f = canopen::driver_fault;
  std::uint32_t faults = 0;
  if ((driver_faults & (f::kDriveFault | f::kEmergency | f::kDriveDisabled | f::kBringUpFailed |
                        f::kDriveReset)) != 0) {
    faults |= kFaultDrive;
  }
  if ((driver_faults & f::kHeartbeatLost) != 0) faults |= kFaultHeartbeatLost;
  if ((driver_faults & (f::kBusOff | f::kSendFailed)) != 0) faults |= kFaultCanBusOff;
  if ((driver_faults & f::kControlStalled) != 0) faults |= kFaultControlOverrun;
  return faults;
}

SupervisedCommand DriveSupervisor::update(const vehicle::AebDecision& aeb,
                                          const canopen::DriverStatus& driver) {
  SupervisedCommand out;
  out.faults = agent_faults(driver.faults);
  out.aeb_active = aeb.braking;
  const vehicle::VehicleCommand& command = aeb.command;
  out.steering = std::isfinite(command.steering) ? command.steering : 0.0;
  const auto brake = [&out](AgentMode mode, std::string detail) {
    out.speed = 0.0;
    out.braking = true;
    out.mode = mode;
    out.detail = std::move(detail);
  };
  if (out.faults != 0) {
    brake(AgentMode::kFault,
          driver.text.empty() ? canopen::describe_faults(driver.faults) : driver.text);
  } else if (aeb.braking || command.emergency_stop) {
    brake(AgentMode::kBraking, "AEB");
  } else if (!std::isfinite(command.speed) || !std::isfinite(command.steering)) {
    brake(AgentMode::kBraking, "non-finite command");
  } else if (!driver.ready) {
    out.speed = 0.0;
    out.mode = AgentMode::kStarting;
    out.detail = "drives not ready";
  } else {
    out.speed = command.speed;
    out.mode = AgentMode::kFollowing;
  }
  return out;
}

}  // namespace react::agent
