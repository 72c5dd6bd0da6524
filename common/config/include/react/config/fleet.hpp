#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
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
  // udp_address: only for bus udp, an IPv4 broadcast (x.x.x.255) or multicast address the bus's
  // datagrams go to; default none: loopback (127.255.255.255, this host only). Setting it is a
  // deliberate choice to carry the bus between hosts, containers or network namespaces (a
  // simulation whose sim_bridge and agents do not share a host).
  std::optional<std::string> udp_address;

  bool operator==(const CanConfig&) const = default;
};

// A robot's two CiA 402 drives (traction in profile velocity mode, steering in profile position
// mode) and how the agent's CANopen driver talks to them (fleet.yaml drives: fleet-wide
// defaults, overridden key by key by robots[].drives). Units are SI unless the key says ms.
// The agent converts this into the driver's options (react_canopen); this library does not
// depend on it.
struct DriveConfig {
  // master_node: the agent's own CANopen node id (its heartbeat is 0x700 + id), 1..127, != the
  // robot's traction_node and steering_node; default 127. Robots sharing one bus need distinct
  // master nodes (not checked).
  std::uint8_t master_node = 127;
  double wheel_radius = 0.03;  // wheel_radius [m], > 0; default 0.03
  double gear_ratio = 10.0;    // gear_ratio: motor revolutions per wheel revolution, > 0; def. 10
  // traction_counts_per_radian: encoder counts per radian of the traction MOTOR shaft (before
  // the gearbox), > 0; default 1000 (a 4096-count encoder: 651.9)
  double traction_counts_per_radian = 1000.0;
  // steering_counts_per_radian: encoder counts per radian of steering angle, > 0; default 10000
  double steering_counts_per_radian = 10000.0;
  double max_speed = 1.0;                   // max_speed [m/s], > 0; default 1
  double max_acceleration = 2.0;            // max_acceleration [m/s^2], > 0; default 2
  double quick_stop_deceleration = 6.0;     // quick_stop_deceleration [m/s^2], > 0; default 6
  double max_steering_angle = 0.5;          // max_steering_angle [rad], in (0, pi/2); default 0.5
  double max_steering_rate = 3.0;           // max_steering_rate [rad/s], > 0; default 3
  double max_steering_acceleration = 30.0;  // max_steering_acceleration [rad/s^2], > 0; def. 30
  std::uint32_t heartbeat_period_ms = 20;   // heartbeat_period_ms: 1..65535; default 20
  // heartbeat_timeout_ms: how long a drive waits for the agent's heartbeat and the agent for a
  // drive's, 1..65535 and > heartbeat_period_ms; default 60
  std::uint32_t heartbeat_timeout_ms = 60;
  std::uint32_t pdo_period_ms = 10;    // pdo_period_ms: 1..1000; default 10
  std::uint32_t sdo_timeout_ms = 100;  // sdo_timeout_ms: 1..60000; default 100
  // command_timeout_ms: the control loop stalled this long -> quick stop, 1..60000; default 100
  std::uint32_t command_timeout_ms = 100;

  bool operator==(const DriveConfig&) const = default;
};

// One robot of the fleet (fleet.yaml robots[]).
struct RobotConfig {
  RobotId id = 0;      // id: required, >= 1, unique in the fleet
  std::string name;    // name: unique, non-empty; default "robot<id>"
  CanConfig can;       // can: required
  DriveConfig drives;  // drives: optional; fleet-level drives with these keys overridden

  bool operator==(const RobotConfig&) const = default;
};

// The whole fleet (config/fleet.yaml). Validated: 1..256 robots, unique ids and names, and no
// two drives with the same node id on the same (bus, interface).
struct FleetConfig {
  std::string source;               // file it was loaded from (for messages); not a key
  std::string name;                 // name: required, non-empty
  DriveConfig drives;               // drives: optional; the defaults of every robot's drives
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
