#pragma once

#include <string_view>

#include "react/can/bus.hpp"
#include "react/config/fleet.hpp"

// From the fleet file's per-robot `can:` section to bus options.
namespace react::can {

// kind and interface from `config` (bus: socketcan | udp, interface: NAME); every other option
// keeps its default. The CANopen node ids are the driver's business.
BusOptions bus_options(const config::CanConfig& config);
// The same with candump logging to `log_file` (empty: no log). The fleet file has no log
// setting: a log is a debugging choice for one run, so the process takes it from a
// command-line flag (e.g. the robot agent's `--can-log FILE`) and passes it here.
BusOptions bus_options(const config::CanConfig& config, std::string_view log_file);

}  // namespace react::can
