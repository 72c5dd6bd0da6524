#pragma once

#include <cstdint>
#include <optional>
#include <string_view>

#include "react/canopen/protocol.hpp"

// Network management (CiA 301 7.2.8): NMT node control commands, the heartbeat that reports a
// node's NMT state, and SYNC.
namespace react::canopen {

// NMT node control command specifiers (byte 0 of the 0x000 frame).
enum class NmtCommand : std::uint8_t {
  kStart = 0x01,                // -> Operational
  kStop = 0x02,                 // -> Stopped
  kEnterPreOperational = 0x80,  // -> Pre-operational
  kResetNode = 0x81,            // reset application and communication parameters, boot again
  kResetCommunication = 0x82,   // reset communication parameters (0x1000..0x1FFF), boot again
};

std::string_view to_string(NmtCommand command);

// One NMT command: 0x000, DLC 2, [command, node] where node 0 addresses every node.
struct NmtMessage {
  NmtCommand command = NmtCommand::kStart;
  NodeId node = 0;  // 0 (all nodes) or 1..127

  bool operator==(const NmtMessage&) const = default;
};

Result<can::CanFrame> encode(const NmtMessage& message);
// Errors: another identifier, DLC != 2, an unknown command specifier, node > 127.
Result<NmtMessage> decode_nmt(const can::CanFrame& frame);
// Whether `message` addresses `node` (directly or as a broadcast).
inline bool addresses(const NmtMessage& message, NodeId node) {
  return message.node == 0 || message.node == node;
}

// The NMT state a heartbeat reports (CiA 301 7.2.8.3.2.2). Initialising is never reported: a
// node leaving it sends the boot-up message, a heartbeat with state 0x00.
enum class NmtState : std::uint8_t {
  kBootUp = 0x00,
  kStopped = 0x04,
  kOperational = 0x05,
  kPreOperational = 0x7F,
};

std::string_view to_string(NmtState state);

// A heartbeat (or boot-up) message: 0x700 + node, DLC 1, [state].
struct Heartbeat {
  NodeId node = kMinNodeId;
  NmtState state = NmtState::kPreOperational;

  bool operator==(const Heartbeat&) const = default;
};

Result<can::CanFrame> encode(const Heartbeat& heartbeat);
// Errors: not a heartbeat identifier, DLC != 1, an unknown state (the node guarding toggle bit 7
// is not part of a heartbeat and is refused too).
Result<Heartbeat> decode_heartbeat(const can::CanFrame& frame);

// SYNC (CiA 301 7.2.5): 0x080 with DLC 0, or DLC 1 carrying a counter 1..240.
struct Sync {
  std::optional<std::uint8_t> counter;  // none: DLC 0

  bool operator==(const Sync&) const = default;
};

Result<can::CanFrame> encode(const Sync& sync);
// Errors: another identifier, DLC > 1, a counter outside 1..240.
Result<Sync> decode_sync(const can::CanFrame& frame);

}  // namespace react::canopen
