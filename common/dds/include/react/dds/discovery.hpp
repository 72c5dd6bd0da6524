#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <string>

// What DDS discovery tells a participant about the others, as plain data (no Fast DDS types):
// react_inspect list builds its topic graph from it.
namespace react::dds {

// An RTPS GUID: a 12-byte prefix naming the participant, then a 4-byte entity id.
using Guid = std::array<std::uint8_t, 16>;

struct DiscoveryEvent {
  enum class Kind : std::uint8_t {
    kParticipantSeen,  // discovered, or changed its QoS (its name may have changed)
    kParticipantGone,  // removed, or dropped when its lease expired
    kWriterSeen,       // discovered, or changed its QoS
    kWriterGone,
    kReaderSeen,
    kReaderGone,
  };
  Kind kind = Kind::kParticipantSeen;
  Guid guid{};        // the participant's or the endpoint's
  std::string name;   // participant: the name it announced (may be empty); endpoint: empty
  std::string topic;  // endpoint: the topic name; participant: empty
  std::string type;   // endpoint: the type name it announced; participant: empty
};

// Called on Fast DDS's discovery thread while Fast DDS holds its discovery lock: copy what is
// needed and return, never call into DDS from it.
using DiscoveryCallback = std::function<void(const DiscoveryEvent&)>;

}  // namespace react::dds
