#include "react/config/fleet.hpp"

#include <algorithm>
#include <cctype>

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
  can.finish();
  return config;
}

FleetConfig read_fleet(const detail::Document& document) {
  FleetConfig fleet;
  fleet.source = document.source.name;
  MapReader root = detail::root_map(document);
  root.required("name", fleet.name, detail::not_empty());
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
