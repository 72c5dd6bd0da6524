#include "react/canopen/nmt.hpp"

#include "bytes.hpp"

namespace react::canopen {

std::string_view to_string(NmtCommand command) {
  switch (command) {
    case NmtCommand::kStart:
      return "start";
    case NmtCommand::kStop:
      return "stop";
    case NmtCommand::kEnterPreOperational:
      return "enter pre-operational";
    case NmtCommand::kResetNode:
      return "reset node";
    case NmtCommand::kResetCommunication:
      return "reset communication";
  }
  return "unknown";
}

std::string_view to_string(NmtState state) {
  switch (state) {
    case NmtState::kBootUp:
      return "boot-up";
    case NmtState::kStopped:
      return "stopped";
    case NmtState::kOperational:
      return "operational";
    case NmtState::kPreOperational:
      return "pre-operational";
  }
  return "unknown";
}

namespace {

bool known_command(std::uint8_t code) {
  switch (static_cast<NmtCommand>(code)) {
    case NmtCommand::kStart:
    case NmtCommand::kStop:
    case NmtCommand::kEnterPreOperational:
    case NmtCommand::kResetNode:
    case NmtCommand::kResetCommunication:
      return true;
  }
  return false;
}

bool known_state(std::uint8_t code) {
  switch (static_cast<NmtState>(code)) {
    case NmtState::kBootUp:
    case NmtState::kStopped:
    case NmtState::kOperational:
    case NmtState::kPreOperational:
      return true;
  }
  return false;
}

}  // namespace

Result<can::CanFrame> encode(const NmtMessage& message) {
  if (message.node > kMaxNodeId) {
    return react::Error{"NMT: node id " + std::to_string(message.node) + " outside 0..127"};
  }
  if (!known_command(static_cast<std::uint8_t>(message.command))) {
    return react::Error{"NMT: unknown command " +
                        hex(static_cast<std::uint8_t>(message.command), 2)};
  }
  can::CanFrame frame = detail::frame_of(kNmtId, 2);
  frame.data[0] = static_cast<std::uint8_t>(message.command);
  frame.data[1] = message.node;
  return frame;
}

Result<NmtMessage> decode_nmt(const can::CanFrame& frame) {
  if (frame.extended() || frame.remote || frame.id != kNmtId) {
    return detail::error(frame, "not an NMT frame (identifier 0x000, standard data frame)");
  }
  if (frame.dlc != 2) {
    return detail::error(frame, "NMT must have DLC 2, got " + std::to_string(frame.dlc));
  }
  if (!known_command(frame.data[0])) {
    return detail::error(frame, "unknown NMT command specifier " + hex(frame.data[0], 2));
  }
  if (frame.data[1] > kMaxNodeId) {
    return detail::error(frame, "NMT node id " + std::to_string(frame.data[1]) + " outside 0..127");
  }
  NmtMessage message;
  message.command = static_cast<NmtCommand>(frame.data[0]);
  message.node = frame.data[1];
  return message;
}

Result<can::CanFrame> encode(const Heartbeat& heartbeat) {
  if (auto ok = detail::check_encode_node(heartbeat.node, "heartbeat"); !ok) return ok.error();
  if (!known_state(static_cast<std::uint8_t>(heartbeat.state))) {
    return react::Error{"heartbeat: unknown NMT state " +
                        hex(static_cast<std::uint8_t>(heartbeat.state), 2)};
  }
  can::CanFrame frame = detail::frame_of(kHeartbeatBase + heartbeat.node, 1);
  frame.data[0] = static_cast<std::uint8_t>(heartbeat.state);
  return frame;
}

Result<Heartbeat> decode_heartbeat(const can::CanFrame& frame) {
  auto node = detail::check_node_frame(frame, kHeartbeatBase, 1, "heartbeat");
  if (!node) return node.error();
  if (!known_state(frame.data[0])) {
    return detail::error(frame, "unknown NMT state " + hex(frame.data[0], 2) +
                                    " in heartbeat (0x00, 0x04, 0x05 or 0x7F)");
  }
  Heartbeat heartbeat;
  heartbeat.node = *node;
  heartbeat.state = static_cast<NmtState>(frame.data[0]);
  return heartbeat;
}

Result<can::CanFrame> encode(const Sync& sync) {
  if (sync.counter && (*sync.counter < 1 || *sync.counter > 240)) {
    return react::Error{"SYNC: counter " + std::to_string(*sync.counter) + " outside 1..240"};
  }
  can::CanFrame frame = detail::frame_of(kSyncId, sync.counter ? 1 : 0);
  if (sync.counter) frame.data[0] = *sync.counter;
  return frame;
}

Result<Sync> decode_sync(const can::CanFrame& frame) {
  if (frame.extended() || frame.remote || frame.id != kSyncId) {
    return detail::error(frame, "not a SYNC frame (identifier 0x080, standard data frame)");
  }
  if (frame.dlc > 1) {
    return detail::error(frame, "SYNC must have DLC 0 or 1, got " + std::to_string(frame.dlc));
  }
  Sync sync;
  if (frame.dlc == 1) {
    if (frame.data[0] < 1 || frame.data[0] > 240) {
      return detail::error(frame,
                           "SYNC counter " + std::to_string(frame.data[0]) + " outside 1..240");
    }
    sync.counter = frame.data[0];
  }
  return sync;
}

}  // namespace react::canopen
