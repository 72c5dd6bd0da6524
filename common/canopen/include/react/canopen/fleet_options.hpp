#pragma once

#include "react/canopen/driver.hpp"
#include "react/config/fleet.hpp"

// From a robot of the fleet file (fleet.yaml: its can and drives blocks) to the options of its
// CiA 402 driver. react_config does not know react_canopen, so the conversion lives here.
namespace react::canopen {

// Node ids, scaling, limits and timing; the fleet file is already validated, and its defaults
// are the driver's (tests/canopen/fleet_options_test.cpp).
Cia402DriverOptions driver_options(const config::RobotConfig& robot);

}  // namespace react::canopen
