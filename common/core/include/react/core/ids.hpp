#pragma once

#include <cstddef>
#include <cstdint>

namespace react {

// Identifies a robot of the fleet (fleet.yaml robots[].id).
using RobotId = std::uint32_t;

// Upper bound on the number of robots of one fleet (the messages' sequence bound).
constexpr std::size_t kMaxRobots = 256;

}  // namespace react
