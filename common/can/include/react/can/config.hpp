#pragma once

#include "react/can/bus.hpp"
#include "react/config/fleet.hpp"

// From the fleet file's per-robot `can:` section to bus options.
namespace react::can {

// kind and interface from `config` (bus: socketcan | udp, interface: NAME); every other option
// keeps its default. The CANopen node ids are the driver's business.
BusOptions bus_options(const config::CanConfig& config);

}  // namespace react::can
