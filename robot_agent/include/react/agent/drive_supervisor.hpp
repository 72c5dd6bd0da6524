#pragma once

#include <cstdint>
#include <string>

#include "react/canopen/driver.hpp"
#include "react/core/agent_status.hpp"
#include "react/core/time.hpp"
#include "react/vehicle/aeb.hpp"

// The agent's reaction to its drives (between the 50 Hz controller and the CiA 402 driver, as
// ros2_control keeps controllers apart from the hardware interface): what the driver reports, a
// drive fault, an active EMCY, a lost heartbeat, bus-off or a down interface, or a stalled
// control loop, makes the agent brake and appear in its status (react/agent_status mode,
// faults and detail). The AEB's decision arrives already applied to the command.
//
// Braking means commanding wheel speed 0: the drive stops at its profile deceleration (the
// driver configures it), and the steering keeps its command. A drive in Fault has stopped by
// itself; one that lost our heartbeat too (its consumer). Faults clear only with the driver's
// own (a fault reset is the agent's decision, not done here).
//
// Pure: no clock, no I/O. One per robot.
namespace react::agent {

// AgentFault bits for the driver's fault flags (canopen::driver_fault):
//   drive fault, EMCY, drive disabled, bring-up failed, drive reset -> kFaultDrive
//   heartbeat lost                                                   -> kFaultHeartbeatLost
//   bus-off / interface down, CAN send failed                        -> kFaultCanBusOff
//   control loop stalled (quick stop latched)                        -> kFaultControlOverrun
// Bus errors (error passive, error frames) alone are not faults: CAN retransmits.
std::uint32_t agent_faults(std::uint32_t driver_faults);

// What the robot brakes with while it does not follow its plans [m/s^2]: the quick stop
// deceleration (0x6085) while the traction drive is in quick stop or fault reaction (CiA 402: both
// ramp down on it with the quick stop and fault reaction options the drives use), else the
// profile deceleration (max_acceleration) that a wheel speed of 0 ramps down with.
double braking_deceleration(const canopen::DriverStatus& driver,
                            const canopen::Cia402DriverOptions& options);

struct SupervisedCommand {
  double speed = 0.0;     // [m/s] for Cia402Driver::command
  double steering = 0.0;  // [rad]
  bool braking = false;   // speed forced to 0 (AEB, or a fault)
  AgentMode mode = AgentMode::kStarting;
  std::uint32_t faults = 0;  // AgentFault bits
  bool aeb_active = false;
  std::string detail;  // why, in words ("" when following)
};

class DriveSupervisor {
 public:
  // One control cycle: the AEB's decision (its command is the controller's, or the emergency
  // stop while it brakes) and the driver's status now.
  //   - any agent fault: brake, mode kFault, detail = the driver's fault text;
  //   - AEB braking: brake, mode kBraking;
  //   - driver not ready yet (bring-up): speed 0, mode kStarting;
  //   - else the command as it is, mode kFollowing.
  // A non-finite command brakes too (never forwarded).
  SupervisedCommand update(const vehicle::AebDecision& aeb, const canopen::DriverStatus& driver);
};

}  // namespace react::agent
