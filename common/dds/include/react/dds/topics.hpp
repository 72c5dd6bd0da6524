#pragma once

#include <chrono>
#include <cstdint>
#include <optional>
#include <string_view>
#include <tuple>

#include "react/core/agent_status.hpp"
#include "react/core/formation.hpp"
#include "react/core/obstacles.hpp"
#include "react/core/occupancy_grid.hpp"
#include "react/core/robot_state.hpp"
#include "react/core/scan.hpp"
#include "react/core/trajectory.hpp"

// The topics of DESIGN.md, each with its domain sample type and its QoS, defined once here.
// A topic trait gives:
//   Sample               the Eigen-based domain type (react/core)
//   kName                the DDS topic name
//   kTypeName            the DDS type name of its IDL type (idl/, module react::msg)
//   kKeyed               whether samples are keyed by robot_id
//   key(sample)          the key (0 for unkeyed topics)
//   sequence(sample)     the number that must increase per writer (and key)
//   qos()                the topic's QoS
namespace react::dds {

enum class Reliability : std::uint8_t { kBestEffort, kReliable };
enum class Durability : std::uint8_t { kVolatile, kTransientLocal };

// The QoS of one topic, applied to its writers and readers alike.
struct TopicQos {
  Reliability reliability = Reliability::kBestEffort;
  Durability durability = Durability::kVolatile;
  int history_depth = 1;  // KEEP_LAST depth, per instance (key)
  // Maximum period between samples of one instance; a reader is told when it is missed.
  std::optional<std::chrono::milliseconds> deadline;
  // Liveliness lease (manual by topic): a writer is alive while it writes a sample at least once
  // per lease; a reader is told when it stops (its process dead, hung or silent), the writer
  // when it has not written within the lease.
  std::optional<std::chrono::milliseconds> liveliness_lease;
  // Large samples (maps, formations with seed paths): history memory is allocated per sample
  // instead of preallocated at the type's maximum size, and writes are asynchronous.
  bool large_samples = false;
};

struct FormationTopic {
  using Sample = Formation;
  static constexpr std::string_view kName = "react/formation";
  static constexpr std::string_view kTypeName = "react::msg::Formation";
  static constexpr bool kKeyed = false;
  static RobotId key(const Sample&) { return 0; }
  static std::uint64_t sequence(const Sample& s) { return s.id; }
  static TopicQos qos();
};

struct TrajectoryTopic {
  using Sample = PlannedTrajectory;
  static constexpr std::string_view kName = "react/trajectory";
  static constexpr std::string_view kTypeName = "react::msg::Trajectory";
  static constexpr bool kKeyed = true;
  static RobotId key(const Sample& s) { return s.robot_id; }
  static std::uint64_t sequence(const Sample& s) { return s.seq; }
  static TopicQos qos();
};

struct RobotStateTopic {
  using Sample = RobotState;
  static constexpr std::string_view kName = "react/robot_state";
  static constexpr std::string_view kTypeName = "react::msg::RobotState";
  static constexpr bool kKeyed = true;
  static RobotId key(const Sample& s) { return s.robot_id; }
  static std::uint64_t sequence(const Sample& s) { return s.seq; }
  static TopicQos qos();
};

struct ScanTopic {
  using Sample = LaserScan;
  static constexpr std::string_view kName = "react/scan";
  static constexpr std::string_view kTypeName = "react::msg::LaserScan";
  static constexpr bool kKeyed = true;
  static RobotId key(const Sample& s) { return s.robot_id; }
  static std::uint64_t sequence(const Sample& s) { return s.seq; }
  static TopicQos qos();
};

struct ObstaclesTopic {
  using Sample = TrackedObstacles;
  static constexpr std::string_view kName = "react/obstacles";
  static constexpr std::string_view kTypeName = "react::msg::TrackedObstacles";
  static constexpr bool kKeyed = false;
  static RobotId key(const Sample&) { return 0; }
  static std::uint64_t sequence(const Sample& s) { return s.seq; }
  static TopicQos qos();
};

struct MapTopic {
  using Sample = OccupancyGrid;
  static constexpr std::string_view kName = "react/map";
  static constexpr std::string_view kTypeName = "react::msg::OccupancyGrid";
  static constexpr bool kKeyed = false;
  static RobotId key(const Sample&) { return 0; }
  // A map carries no sequence number: its stamp must increase instead.
  static std::uint64_t sequence(const Sample& s) { return static_cast<std::uint64_t>(s.stamp); }
  static TopicQos qos();
};

struct AgentStatusTopic {
  using Sample = AgentStatus;
  static constexpr std::string_view kName = "react/agent_status";
  static constexpr std::string_view kTypeName = "react::msg::AgentStatus";
  static constexpr bool kKeyed = true;
  static RobotId key(const Sample& s) { return s.robot_id; }
  static std::uint64_t sequence(const Sample& s) { return s.seq; }
  static TopicQos qos();
};

// Every topic above, for code that visits them all (react_inspect, tests).
using AllTopics = std::tuple<FormationTopic, TrajectoryTopic, RobotStateTopic, ScanTopic,
                             ObstaclesTopic, MapTopic, AgentStatusTopic>;

}  // namespace react::dds
