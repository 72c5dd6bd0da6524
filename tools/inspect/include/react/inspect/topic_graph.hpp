#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "react/dds/discovery.hpp"

// What `react_inspect list` learns from DDS discovery: participants and their endpoints, and
// from those the topics. Pure bookkeeping, fed from a participant's discovery events (list.cpp).
namespace react::inspect {

using dds::Guid;

enum class EndpointKind : std::uint8_t { kWriter, kReader };

struct TopicSummary {
  std::string name;
  // Type names the endpoints announced; more than one means they will not match.
  std::set<std::string> types;
  std::size_t writers = 0;
  std::size_t readers = 0;
  // Participant name -> number of its writers (readers) on the topic. A participant not (yet)
  // discovered, or without a name, appears as its GUID prefix.
  std::map<std::string, std::size_t> writer_participants;
  std::map<std::string, std::size_t> reader_participants;
};

class TopicGraph {
 public:
  // One discovery event: the matching call below.
  void apply(const dds::DiscoveryEvent& event);
  // Discovered, or changed its QoS (the name may have changed).
  void participant_seen(const Guid& guid, std::string name);
  // Removed or dropped (lease expired): its endpoints go with it.
  void participant_gone(const Guid& guid);
  void endpoint_seen(const Guid& guid, EndpointKind kind, std::string topic, std::string type);
  void endpoint_gone(const Guid& guid);

  // Every topic with at least one endpoint, by name.
  std::vector<TopicSummary> topics() const;
  std::size_t participant_count() const { return participants_.size(); }
  // Every participant discovered, endpoints or not, by name (a running process that created no
  // endpoint is worth seeing too), with how many share each name.
  std::map<std::string, std::size_t> participant_names() const;

 private:
  using Prefix = std::array<std::uint8_t, 12>;
  struct Endpoint {
    EndpointKind kind;
    std::string topic;
    std::string type;
  };

  static Prefix prefix_of(const Guid& guid);
  std::string participant_name(const Prefix& prefix) const;

  std::map<Prefix, std::string> participants_;
  std::map<Guid, Endpoint> endpoints_;
};

// "01.0f.3a.…" (the 12 bytes of the prefix in hexadecimal).
std::string format_prefix(const Guid& guid);

// The topics as text, one block per topic:
//   react/robot_state [react::msg::RobotState] 1 writer, 2 readers
//     writers: react_sim_bridge
//     readers: react_agent/1, react_agent/2
// A topic that is not one of react's is marked "(not a react topic)"; a react topic announced
// with another type than react's says so (its endpoints do not match the fleet's).
std::string format_topics(const std::vector<TopicSummary>& topics);

// "participants: react_agent/1, react_sim_bridge (x2)"; "" without any.
std::string format_participants(const std::map<std::string, std::size_t>& names);

}  // namespace react::inspect
