#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include "react/can/frame.hpp"
#include "react/core/result.hpp"

// The CiA 301 subset this library speaks: node ids and the identifiers (COB-IDs) of the
// predefined connection set (CiA 301 7.3.5), which every drive uses out of the box:
//
//   NMT 0x000 | SYNC 0x080 | EMCY 0x080+node | TPDO1 0x180+node | RPDO1 0x200+node |
//   SDO server->client 0x580+node | SDO client->server 0x600+node | heartbeat 0x700+node
//
// Every codec in this library is a pure function between can::CanFrame and a typed message and
// refuses frames it cannot read with a react::Error naming the frame and the rule it broke.
namespace react::canopen {

// A CANopen node id, 1..127 (0 addresses every node in NMT commands only).
using NodeId = std::uint8_t;
inline constexpr NodeId kMinNodeId = 1;
inline constexpr NodeId kMaxNodeId = 127;

inline constexpr bool valid_node_id(int node) { return node >= kMinNodeId && node <= kMaxNodeId; }

// Base identifiers of the predefined connection set (CiA 301 Table 73).
inline constexpr std::uint32_t kNmtId = 0x000;
inline constexpr std::uint32_t kSyncId = 0x080;
inline constexpr std::uint32_t kEmcyBase = 0x080;
inline constexpr std::uint32_t kTpdo1Base = 0x180;
inline constexpr std::uint32_t kRpdo1Base = 0x200;
inline constexpr std::uint32_t kSdoResponseBase = 0x580;  // server -> client ("TSDO")
inline constexpr std::uint32_t kSdoRequestBase = 0x600;   // client -> server ("RSDO")
inline constexpr std::uint32_t kHeartbeatBase = 0x700;

// The services of the subset, as told apart by the identifier.
enum class Service : std::uint8_t {
  kNmt,          // 0x000
  kSync,         // 0x080
  kEmcy,         // 0x081..0x0FF
  kTpdo1,        // 0x181..0x1FF
  kRpdo1,        // 0x201..0x27F
  kSdoResponse,  // 0x581..0x5FF
  kSdoRequest,   // 0x601..0x67F
  kHeartbeat,    // 0x701..0x77F
};

std::string_view to_string(Service service);

// What an identifier is: the service and the node it belongs to (0 for NMT and SYNC).
struct CobId {
  Service service = Service::kNmt;
  NodeId node = 0;

  bool operator==(const CobId&) const = default;
};

// The identifier of `service` for `node`; `node` is ignored for NMT and SYNC. Precondition:
// valid_node_id(node) for the per-node services (the codecs check it and fail otherwise).
std::uint32_t cob_id(Service service, NodeId node);

// Which service and node a frame belongs to. Errors: an extended (29-bit) identifier, a remote
// frame (CiA 301 advises against RTR, this subset never uses it), an identifier outside the
// subset (TPDO2..4, RPDO2..4, LSS, node id 0 of a per-node service, ...).
Result<CobId> classify(const can::CanFrame& frame);

// "0x1A3", for messages.
std::string hex(std::uint32_t value, int digits = 0);

}  // namespace react::canopen
