#include "react/config/fleet.hpp"

#include <arpa/inet.h>

#include <algorithm>
#include <cctype>
#include <numbers>

#include "reader.hpp"

namespace react::config {
namespace {

using detail::MapReader;
using detail::ValueReader;

std::string robot_path(std::size_t index) { return "robots[" + std::to_string(index) + "]"; }

struct InterfaceCheck {
  CanBusKind bus;
  std::optional<std::string> operator()(const std::string& interface) const {
    if (interface.empty()) {
      return "must not be empty";
    }
    if (std::any_of(interface.begin(), interface.end(),
                    [](unsigned char c) { return std::isspace(c) != 0 || std::iscntrl(c) != 0; })) {
      return "must not contain whitespace, got '" + interface + "'";
    }
    if (bus == CanBusKind::kSocketCan && interface.size() > kMaxSocketCanInterfaceLength) {
      return "must be at most " + std::to_string(kMaxSocketCanInterfaceLength) +
             " characters for socketcan, got " + std::to_string(interface.size()) + " ('" +
             interface + "')";
    }
    return std::nullopt;
  }
};

// Rejects a node id already used on the same (bus, interface) by an earlier robot.
void check_node_unique(MapReader& can, std::string_view key, int node, const CanConfig& config,
                       const std::vector<RobotConfig>& earlier) {
  for (std::size_t j = 0; j < earlier.size(); ++j) {
    const CanConfig& other = earlier[j].can;
    if (other.bus != config.bus || other.interface != config.interface) {
      continue;
    }
    const char* other_key = nullptr;
    if (other.traction_node == node) {
      other_key = "traction_node";
    } else if (other.steering_node == node) {
      other_key = "steering_node";
    }
    if (other_key != nullptr) {
      can.fail_at(key, "duplicate node id " + std::to_string(node) + " on " +
                           std::string(to_string(config.bus)) + " interface '" + config.interface +
                           "' (also " + robot_path(j) + ".can." + other_key + ")");
    }
  }
}

CanConfig read_can(MapReader& can, const std::vector<RobotConfig>& earlier) {
  CanConfig config;
  can.optional_enum("bus", config.bus,
                    {{"socketcan", CanBusKind::kSocketCan}, {"udp", CanBusKind::kUdp}});
  can.required("interface", config.interface, InterfaceCheck{config.bus});
  const auto node_range = detail::in_closed(kMinCanNodeId, kMaxCanNodeId);
  can.optional("traction_node", config.traction_node, node_range);
  can.optional("steering_node", config.steering_node, node_range);
  if (config.steering_node == config.traction_node) {
    can.fail_at("steering_node",
                "must differ from traction_node (" + std::to_string(config.traction_node) + ")");
  }
  check_node_unique(can, "traction_node", config.traction_node, config, earlier);
  check_node_unique(can, "steering_node", config.steering_node, config, earlier);
  can.optional("udp_address", config.udp_address, [](const std::string& address) {
    in_addr parsed{};
    if (inet_pton(AF_INET, address.c_str(), &parsed) != 1) {
      return std::optional<std::string>("must be an IPv4 address (a.b.c.d), got '" + address + "'");
    }
    return std::optional<std::string>();
  });
  if (config.udp_address && config.bus != CanBusKind::kUdp) {
    can.fail_at("udp_address", "is only for bus: udp");
  }
  can.finish();
  return config;
}

// Every key of a drives map over `base`; the rules between keys are checked on the result.
DriveConfig read_drives(MapReader& map, DriveConfig base) {
  const auto positive = detail::greater_than(0.0);
  map.optional("master_node", base.master_node, detail::in_closed(kMinCanNodeId, kMaxCanNodeId));
  map.optional("wheel_radius", base.wheel_radius, positive);
  map.optional("gear_ratio", base.gear_ratio, positive);
  map.optional("traction_counts_per_radian", base.traction_counts_per_radian, positive);
  map.optional("steering_counts_per_radian", base.steering_counts_per_radian, positive);
  map.optional("max_speed", base.max_speed, positive);
  map.optional("max_acceleration", base.max_acceleration, positive);
  map.optional("quick_stop_deceleration", base.quick_stop_deceleration, positive);
  map.optional("max_steering_angle", base.max_steering_angle,
               [](double angle) -> std::optional<std::string> {
                 if (angle > 0.0 && angle < std::numbers::pi / 2.0) return std::nullopt;
                 return "must be in (0, pi/2), got " + detail::format_number(angle);
               });
  map.optional("max_steering_rate", base.max_steering_rate, positive);
  map.optional("max_steering_acceleration", base.max_steering_acceleration, positive);
  const auto u16_ms = detail::in_closed<std::int64_t>(1, 65535);
  map.optional("heartbeat_period_ms", base.heartbeat_period_ms, u16_ms);
  map.optional("heartbeat_timeout_ms", base.heartbeat_timeout_ms, u16_ms);
  map.optional("pdo_period_ms", base.pdo_period_ms, detail::in_closed<std::int64_t>(1, 1000));
  map.optional("sdo_timeout_ms", base.sdo_timeout_ms, detail::in_closed<std::int64_t>(1, 60000));
  map.optional("command_timeout_ms", base.command_timeout_ms,
               detail::in_closed<std::int64_t>(1, 60000));
  if (base.heartbeat_timeout_ms <= base.heartbeat_period_ms) {
    // CiA 301: a consumer's heartbeat time must exceed the producer's.
    map.fail_at("heartbeat_timeout_ms", "must be > heartbeat_period_ms (" +
                                            std::to_string(base.heartbeat_period_ms) + "), got " +
                                            std::to_string(base.heartbeat_timeout_ms));
  }
  map.finish();
  return base;
}

// The robot's drives: the fleet's defaults with its own keys; the master node must not be one
// of its drives.
DriveConfig read_robot_drives(MapReader& entry, const DriveConfig& defaults, const CanConfig& can) {
  MapReader map = entry.optional_map("drives");
  DriveConfig drives = read_drives(map, defaults);
  for (const auto& [key, node] :
       {std::pair<const char*, int>{"traction_node", can.traction_node},
        std::pair<const char*, int>{"steering_node", can.steering_node}}) {
    if (drives.master_node == node) {
      map.fail_at("master_node",
                  "must differ from can." + std::string(key) + " (" + std::to_string(node) + ")");
    }
  }
  return drives;
}

FleetConfig read_fleet(const detail::Document& document) {
  FleetConfig fleet;
  fleet.source = document.source.name;
  MapReader root = detail::root_map(document);
  root.required("name", fleet.name, detail::not_empty());
  MapReader drives = root.optional_map("drives");
  fleet.drives = read_drives(drives, DriveConfig{});
  const std::vector<ValueReader> robots = root.required_sequence("robots", 1, kMaxRobots);
  root.finish();

  fleet.robots.reserve(robots.size());
  for (std::size_t i = 0; i < robots.size(); ++i) {
    MapReader entry = robots[i].as_map();
    RobotConfig robot;
    entry.required("id", robot.id, detail::at_least(1));
    for (std::size_t j = 0; j < fleet.robots.size(); ++j) {
      if (fleet.robots[j].id == robot.id) {
        entry.fail_at("id", "duplicate robot id " + std::to_string(robot.id) + " (also " +
                                robot_path(j) + ")");
      }
    }
    robot.name = "robot" + std::to_string(robot.id);
    entry.optional("name", robot.name, detail::not_empty());
    for (std::size_t j = 0; j < fleet.robots.size(); ++j) {
      if (fleet.robots[j].name == robot.name) {
        entry.fail_at("name",
                      "duplicate robot name '" + robot.name + "' (also " + robot_path(j) + ")");
      }
    }
    MapReader can = entry.required_map("can");
    robot.can = read_can(can, fleet.robots);
    robot.drives = read_robot_drives(entry, fleet.drives, robot.can);
    entry.finish();
    fleet.robots.push_back(std::move(robot));
  }
  return fleet;
}

}  // namespace

std::string_view to_string(CanBusKind kind) {
  switch (kind) {
    case CanBusKind::kSocketCan:
      return "socketcan";
    case CanBusKind::kUdp:
      return "udp";
  }
  return "unknown";
}

std::vector<RobotId> FleetConfig::robot_ids() const {
  std::vector<RobotId> ids;
  ids.reserve(robots.size());
  for (const RobotConfig& robot : robots) {
    ids.push_back(robot.id);
  }
  return ids;
}

const RobotConfig* FleetConfig::find_robot(RobotId id) const {
  for (const RobotConfig& robot : robots) {
    if (robot.id == id) {
      return &robot;
    }
  }
  return nullptr;
}

FleetConfig load_fleet(const std::filesystem::path& file) {
  return read_fleet(detail::read_document(file));
}

FleetConfig parse_fleet(std::string_view yaml, std::string_view source_name) {
  return read_fleet(detail::parse_document(yaml, source_name));
}

}  // namespace react::config
