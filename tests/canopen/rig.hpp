#pragma once

// A robot's CAN side in simulated time: the agent's Cia402Driver on one CanBus object, the two
// virtual drives behind another on the same bus, and the agent's 50 Hz control loop as a hook.

#include <functional>
#include <memory>
#include <string>

#include "react/can/bus.hpp"
#include "react/canopen/driver.hpp"
#include "react/canopen/virtual_drive.hpp"
#include "sim.hpp"

namespace react::canopen::test {

// Opens one more participant of the same bus each call.
using BusFactory = std::function<std::unique_ptr<can::CanBus>()>;

// An in-memory loopback bus (pure logic tests).
BusFactory loopback_factory();
// The user-space UDP bus of react_can, on a bus name unique to this call.
BusFactory udp_factory(const std::string& stem);
// SocketCAN on an existing interface.
BusFactory socketcan_factory(const std::string& interface);

struct RigOptions {
  Cia402DriverOptions driver;
  VirtualDriveOptions traction;
  VirtualDriveOptions steering;
};

// The defaults of both sides, the drives on the driver's node ids.
RigOptions default_rig_options();

class Rig {
 public:
  explicit Rig(const BusFactory& make, const RigOptions& options = default_rig_options());

  // Powers the drives on, starts the driver, and runs until it is ready (false if not within
  // `limit` of simulated time).
  bool bring_up(TimeNs limit = 3 * kSecond);

  // The control loop: command (speed, steering) every 20 ms from now on.
  void control(double speed_mps, double steering_rad);
  void stop_control() { controlling_ = false; }
  TimeNs last_command() const { return last_command_; }

  // The drives' own motion in the robot's units.
  double traction_speed() const;  // [m/s]
  double steering_angle() const;  // [rad]

  SimHarness sim;
  RigOptions options;
  std::unique_ptr<can::CanBus> master_bus;
  std::unique_ptr<can::CanBus> drive_bus;
  std::unique_ptr<Cia402Driver> driver;
  std::unique_ptr<VirtualCia402Drive> traction;
  std::unique_ptr<VirtualCia402Drive> steering;
  std::size_t master = 0;  // endpoint indices
  std::size_t drives = 0;

 private:
  bool controlling_ = false;
  double speed_ = 0.0;
  double steering_ = 0.0;
  TimeNs next_command_ = 0;
  TimeNs last_command_ = 0;
};

}  // namespace react::canopen::test
