#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "react/core/ids.hpp"

// The fleet: which robots exist and how each one's drives are reached over CAN
// (config/fleet.yaml; reference in docs/configuration.md).
namespace react::config {

// How a robot's CAN bus is reached.
enum class CanBusKind {
  kSocketCan,  // "socketcan": a Linux kernel CAN interface (can0, vcan0, ...)
  kUdp,        // "udp": the user-space bus over UDP loopback, for hosts without kernel CAN
};

// "socketcan" or "udp".
std::string_view to_string(CanBusKind kind);

// Longest interface name a SocketCAN interface can have (IFNAMSIZ - 1).
inline constexpr std::size_t kMaxSocketCanInterfaceLength = 15;
// CANopen node ids are 1..127.
inline constexpr int kMinCanNodeId = 1;
inline constexpr int kMaxCanNodeId = 127;

// The CAN side of one robot (fleet.yaml robots[].can).
struct CanConfig {
  CanBusKind bus = CanBusKind::kSocketCan;  // bus: socketcan | udp; default socketcan
  std::string interface;                    // interface: required, non-empty, no whitespace;
                                            //   at most 15 characters for socketcan
  std::uint8_t traction_node = 1;           // traction_node: CANopen node id of the traction drive,
                                            //   1..127; default 1
  std::uint8_t steering_node = 2;           // steering_node: CANopen node id of the steering drive,
                                            //   1..127, != traction_node; default 2

  bool operator==(const CanConfig&) const = default;
};

// One robot of the fleet (fleet.yaml robots[]).
struct RobotConfig {
  RobotId id = 0;    // id: required, >= 1, unique in the fleet
  std::string name;  // name: unique, non-empty; default "robot<id>"
  CanConfig can;     // can: required

  bool operator==(const RobotConfig&) const = default;
};

// The whole fleet (config/fleet.yaml). Validated: 1..256 robots, unique ids and names, and no
// two drives with the same node id on the same (bus, interface).
struct FleetConfig {
  std::string source;               // file it was loaded from (for messages); not a key
  std::string name;                 // name: required, non-empty
  std::vector<RobotConfig> robots;  // robots: required, 1..256 entries, in file order

  // The robot ids in file order.
  std::vector<RobotId> robot_ids() const;
  // The robot with this id, or nullptr.
  const RobotConfig* find_robot(RobotId id) const;

  // Compares every field, `source` included.
  bool operator==(const FleetConfig&) const = default;
};

// Reads and validates a fleet file. Throws ConfigError.
FleetConfig load_fleet(const std::filesystem::path& file);
// The same from text; `source_name` names it in errors. Throws ConfigError.
FleetConfig parse_fleet(std::string_view yaml, std::string_view source_name);

}  // namespace react::config
