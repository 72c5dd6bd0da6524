#include "react/canopen/protocol.hpp"

#include <cstdio>
#include <optional>

#include "bytes.hpp"

namespace react::canopen {

std::string_view to_string(Service service) {
  switch (service) {
    case Service::kNmt:
      return "NMT";
    case Service::kSync:
      return "SYNC";
    case Service::kEmcy:
      return "EMCY";
    case Service::kTpdo1:
      return "TPDO1";
    case Service::kRpdo1:
      return "RPDO1";
    case Service::kSdoResponse:
      return "SDO response";
    case Service::kSdoRequest:
      return "SDO request";
    case Service::kHeartbeat:
      return "heartbeat";
  }
  return "unknown";
}

std::uint32_t cob_id(Service service, NodeId node) {
  switch (service) {
    case Service::kNmt:
      return kNmtId;
    case Service::kSync:
      return kSyncId;
    case Service::kEmcy:
      return kEmcyBase + node;
    case Service::kTpdo1:
      return kTpdo1Base + node;
    case Service::kRpdo1:
      return kRpdo1Base + node;
    case Service::kSdoResponse:
      return kSdoResponseBase + node;
    case Service::kSdoRequest:
      return kSdoRequestBase + node;
    case Service::kHeartbeat:
      return kHeartbeatBase + node;
  }
  return kNmtId;
}

Result<CobId> classify(const can::CanFrame& frame) {
  if (frame.extended()) {
    return detail::error(frame, "extended identifier: CANopen (CiA 301) uses 11-bit identifiers");
  }
  if (frame.remote) {
    return detail::error(frame, "remote frame: not used by this CANopen subset");
  }
  if (frame.id == kNmtId) return CobId{Service::kNmt, 0};
  if (frame.id == kSyncId) return CobId{Service::kSync, 0};
  // The function code is the top 4 bits of the 11-bit identifier, the node id the low 7.
  const std::uint32_t base = frame.id & 0x780;
  const auto node = static_cast<NodeId>(frame.id & 0x7F);
  std::optional<Service> service;
  switch (base) {
    case kEmcyBase:
      service = Service::kEmcy;
      break;
    case kTpdo1Base:
      service = Service::kTpdo1;
      break;
    case kRpdo1Base:
      service = Service::kRpdo1;
      break;
    case kSdoResponseBase:
      service = Service::kSdoResponse;
      break;
    case kSdoRequestBase:
      service = Service::kSdoRequest;
      break;
    case kHeartbeatBase:
      service = Service::kHeartbeat;
      break;
    default:
      break;
  }
  if (!service) {
    return detail::error(frame,
                         "unknown identifier: not NMT, SYNC, EMCY, TPDO1, RPDO1, SDO or "
                         "heartbeat of the predefined connection set");
  }
  if (node == 0) {
    return detail::error(frame, "unknown identifier: node id 0 is not a node");
  }
  return CobId{*service, node};
}

std::string hex(std::uint32_t value, int digits) {
  char buffer[16];
  std::snprintf(buffer, sizeof buffer, "0x%0*X", digits, value);
  return buffer;
}

namespace detail {

std::string frame_prefix(const can::CanFrame& frame) {
  return "frame " + can::to_string(frame) + ": ";
}

Result<NodeId> check_node_frame(const can::CanFrame& frame, std::uint32_t base, std::uint8_t dlc,
                                const char* what) {
  if (frame.extended() || frame.remote || (frame.id & 0x780) != base || (frame.id & 0x7F) == 0) {
    return error(frame, std::string(what) + " needs an identifier in " + hex(base + 1, 3) + ".." +
                            hex(base + 0x7F, 3) + " (standard data frame)");
  }
  if (frame.dlc != dlc) {
    return error(frame, std::string(what) + " must have DLC " + std::to_string(dlc) + ", got " +
                            std::to_string(frame.dlc));
  }
  return static_cast<NodeId>(frame.id & 0x7F);
}

}  // namespace detail
}  // namespace react::canopen
