// The SDO server of the virtual drive: its object dictionary (the entries the driver uses, and
// the ones that describe them) and expedited upload/download against it.

#include <cmath>

#include "react/canopen/objects.hpp"
#include "react/canopen/virtual_drive.hpp"

namespace react::canopen {
namespace {

constexpr TimeNs kNsPerMs = 1'000'000;

// Which drives have an entry.
enum Kinds : std::uint8_t { kTractionOnly = 1, kSteeringOnly = 2, kBoth = 3 };

struct Entry {
  std::uint16_t index;
  std::uint8_t subindex;
  std::uint8_t size;  // bytes
  bool writable;
  std::uint8_t kinds;
};

// Supported drive modes 0x6502 (u32, ro): bit 0 profile position, bit 2 profile velocity.
constexpr ObjectAddress kSupportedModes{0x6502, 0};

constexpr Entry kEntries[] = {
    {0x1000, 0, 4, false, kBoth},                                       // device type
    {0x1001, 0, 1, false, kBoth},                                       // error register
    {0x1016, 0, 1, false, kBoth},         {0x1016, 1, 4, true, kBoth},  // consumer heartbeat
    {0x1017, 0, 2, true, kBoth},                                        // producer heartbeat
    {0x1029, 0, 1, false, kBoth},         {0x1029, 1, 1, true, kBoth},  // error behaviour
    {0x1400, 0, 1, false, kBoth},         {0x1400, 1, 4, false, kBoth},
    {0x1400, 2, 1, false, kBoth},         {0x1600, 0, 1, false, kBoth},
    {0x1600, 1, 4, false, kBoth},         {0x1600, 2, 4, false, kBoth},
    {0x1800, 0, 1, false, kBoth},         {0x1800, 1, 4, false, kBoth},
    {0x1800, 2, 1, true, kBoth},          {0x1800, 3, 2, false, kBoth},
    {0x1800, 5, 2, true, kBoth},          {0x1A00, 0, 1, false, kBoth},
    {0x1A00, 1, 4, false, kBoth},         {0x1A00, 2, 4, false, kBoth},
    {0x6007, 0, 2, true, kBoth},          // abort connection option code
    {0x603F, 0, 2, false, kBoth},         // error code
    {0x6040, 0, 2, true, kBoth},          // controlword
    {0x6041, 0, 2, false, kBoth},         // statusword
    {0x605A, 0, 2, true, kBoth},          // quick stop option code
    {0x6060, 0, 1, true, kBoth},          // modes of operation
    {0x6061, 0, 1, false, kBoth},         // modes of operation display
    {0x6064, 0, 4, false, kBoth},         // position actual value
    {0x606C, 0, 4, false, kBoth},         // velocity actual value
    {0x607A, 0, 4, true, kSteeringOnly},  // target position
    {0x607D, 0, 1, false, kSteeringOnly}, {0x607D, 1, 4, true, kSteeringOnly},
    {0x607D, 2, 4, true, kSteeringOnly},  // software position limit
    {0x607F, 0, 4, true, kBoth},          // max profile velocity
    {0x6081, 0, 4, true, kSteeringOnly},  // profile velocity
    {0x6083, 0, 4, true, kBoth},          // profile acceleration
    {0x6084, 0, 4, true, kBoth},          // profile deceleration
    {0x6085, 0, 4, true, kBoth},          // quick stop deceleration
    {0x60FF, 0, 4, true, kTractionOnly},  // target velocity
    {0x6502, 0, 4, false, kBoth},         // supported drive modes
};

std::uint8_t kind_bit(DriveKind kind) {
  return kind == DriveKind::kTraction ? kTractionOnly : kSteeringOnly;
}

// The entry at `address` for a drive of `kind`, or the abort code saying why there is none.
const Entry* find_entry(ObjectAddress address, DriveKind kind, std::uint32_t& abort) {
  bool index_exists = false;
  for (const Entry& entry : kEntries) {
    if (entry.index != address.index || (entry.kinds & kind_bit(kind)) == 0) continue;
    index_exists = true;
    if (entry.subindex == address.subindex) return &entry;
  }
  abort = index_exists ? kAbortNoSubindex : kAbortNoObject;
  return nullptr;
}

SdoData of_size(std::uint32_t value, std::uint8_t size) {
  SdoData data = SdoData::u32(value);
  data.size = size;
  return data;
}

}  // namespace

void VirtualCia402Drive::handle_sdo(const can::CanFrame& frame, TimeNs now) {
  if (nmt_ != VirtualNmtState::kPreOperational && nmt_ != VirtualNmtState::kOperational) return;
  auto request = decode_sdo_request(frame);
  if (!request) {
    ++counters_.malformed;
    if (frame.dlc == 8) {
      // A request we cannot serve (segmented, block, reserved bits) still gets an answer.
      const ObjectAddress address{static_cast<std::uint16_t>(frame.data[1] | frame.data[2] << 8),
                                  frame.data[3]};
      ++counters_.sdo;
      ++counters_.sdo_aborts;
      send(encode(SdoResponse::abort(options_.node, address, kAbortCommandSpecifier)));
    }
    return;
  }
  if (request->kind == SdoRequest::Kind::kAbort) return;  // nothing runs that could be aborted
  const SdoResponse response = serve(*request, now);
  ++counters_.sdo;
  if (response.kind == SdoResponse::Kind::kAbort) ++counters_.sdo_aborts;
  send(encode(response));
}

SdoResponse VirtualCia402Drive::serve(const SdoRequest& request, TimeNs now) {
  if (request.kind == SdoRequest::Kind::kUpload) {
    SdoData data;
    const std::uint32_t abort = read_object(request.address, data);
    if (abort != 0) return SdoResponse::abort(options_.node, request.address, abort);
    return SdoResponse::uploaded(options_.node, request.address, data);
  }
  const std::uint32_t abort =
      write_object(request.address, request.data, request.size_indicated, now);
  if (abort != 0) return SdoResponse::abort(options_.node, request.address, abort);
  return SdoResponse::downloaded(options_.node, request.address);
}

std::uint32_t VirtualCia402Drive::read_object(ObjectAddress address, SdoData& out) const {
  std::uint32_t abort = 0;
  const Entry* entry = find_entry(address, options_.kind, abort);
  if (entry == nullptr) return abort;
  const PdoMapping mapping = pdo_mapping(options_.kind);
  const auto& p = parameters_;
  std::uint32_t value = 0;
  switch (address.index) {
    case 0x1000:
      value = od::kDeviceTypeServo402;
      break;
    case 0x1001:
      value = error_register_;
      break;
    case 0x1016:
      value = address.subindex == 0 ? 1 : p.consumer_heartbeat;
      break;
    case 0x1017:
      value = p.producer_heartbeat_ms;
      break;
    case 0x1029:
      value = address.subindex == 0 ? 1 : p.error_behaviour;
      break;
    case 0x1400:
      value = address.subindex == 0 ? 2 : address.subindex == 1 ? kRpdo1Base + options_.node : 255;
      break;
    case 0x1600:
      value = address.subindex == 0 ? 2 : mapping.rpdo1[address.subindex - 1];
      break;
    case 0x1800:
      switch (address.subindex) {
        case 0:
          value = 5;
          break;
        case 1:
          value = kTpdo1Base + options_.node;
          break;
        case 2:
          value = p.tpdo1_transmission_type;
          break;
        case 5:
          value = p.tpdo1_event_timer_ms;
          break;
        default:
          value = 0;  // inhibit time: none
          break;
      }
      break;
    case 0x1A00:
      value = address.subindex == 0 ? 2 : mapping.tpdo1[address.subindex - 1];
      break;
    case 0x6007:
      value = static_cast<std::uint16_t>(p.abort_connection_option);
      break;
    case 0x603F:
      value = error_code_;
      break;
    case 0x6040:
      value = machine_.controlword();
      break;
    case 0x6041:
      value = statusword_;
      break;
    case 0x605A:
      value = static_cast<std::uint16_t>(p.quick_stop_option);
      break;
    case 0x6060:
    case 0x6061:
      value = static_cast<std::uint8_t>(p.mode_of_operation);
      break;
    case 0x6064:
      value = static_cast<std::uint32_t>(static_cast<std::int32_t>(std::lround(motor_.position())));
      break;
    case 0x606C:
      value = static_cast<std::uint32_t>(static_cast<std::int32_t>(std::lround(motor_.velocity())));
      break;
    case 0x607A:
      value = static_cast<std::uint32_t>(p.target_position);
      break;
    case 0x607D:
      value = address.subindex == 0   ? 2
              : address.subindex == 1 ? static_cast<std::uint32_t>(p.position_limit_min)
                                      : static_cast<std::uint32_t>(p.position_limit_max);
      break;
    case 0x607F:
      value = p.max_profile_velocity;
      break;
    case 0x6081:
      value = p.profile_velocity;
      break;
    case 0x6083:
      value = p.profile_acceleration;
      break;
    case 0x6084:
      value = p.profile_deceleration;
      break;
    case 0x6085:
      value = p.quick_stop_deceleration;
      break;
    case 0x60FF:
      value = static_cast<std::uint32_t>(p.target_velocity);
      break;
    case kSupportedModes.index:
      value = options_.kind == DriveKind::kTraction ? 0x04 : 0x01;
      break;
    default:
      return kAbortNoObject;
  }
  out = of_size(value, entry->size);
  return 0;
}

std::uint32_t VirtualCia402Drive::write_object(ObjectAddress address, const SdoData& data,
                                               bool size_indicated, TimeNs now) {
  std::uint32_t abort = 0;
  const Entry* entry = find_entry(address, options_.kind, abort);
  if (entry == nullptr) return abort;
  if (!entry->writable) return kAbortReadOnly;
  if (size_indicated && data.size != entry->size) return kAbortLengthMismatch;
  SdoData value = data;
  value.size = entry->size;  // without a size indication, the entry's own
  const std::uint32_t u = value.as_unsigned();
  const std::int32_t s = value.as_signed();
  auto& p = parameters_;
  switch (address.index) {
    case 0x1016:
      if ((u >> 24) != 0 || ((u >> 16) & 0xFF) > kMaxNodeId) return kAbortInvalidValue;
      p.consumer_heartbeat = u;
      consumer_armed_ = false;  // monitoring starts again with the next heartbeat
      consumer_lost_ = false;
      break;
    case 0x1017:
      p.producer_heartbeat_ms = static_cast<std::uint16_t>(u);
      next_heartbeat_ = now + p.producer_heartbeat_ms * kNsPerMs;
      break;
    case 0x1029:
      if (u > 2) return kAbortInvalidValue;
      p.error_behaviour = static_cast<std::uint8_t>(u);
      break;
    case 0x1800:
      if (address.subindex == 2) {
        if (u != 254 && u != 255) return kAbortInvalidValue;  // synchronous types unsupported
        p.tpdo1_transmission_type = static_cast<std::uint8_t>(u);
      } else {
        p.tpdo1_event_timer_ms = static_cast<std::uint16_t>(u);
        next_tpdo_ = now + p.tpdo1_event_timer_ms * kNsPerMs;
      }
      break;
    case 0x6007:
      if (s < 0 || s > 3) return kAbortInvalidValue;
      p.abort_connection_option = static_cast<std::int16_t>(s);
      break;
    case 0x6040:
      apply_controlword(static_cast<std::uint16_t>(u));
      break;
    case 0x605A:
      if (!valid_quick_stop_option(static_cast<std::int16_t>(s))) return kAbortInvalidValue;
      p.quick_stop_option = static_cast<std::int16_t>(s);
      break;
    case 0x6060:
      // Only the mode this drive's PDO mapping serves (and 0, no mode).
      if (s != 0 && s != mode_of_operation(options_.kind)) return kAbortInvalidValue;
      p.mode_of_operation = static_cast<std::int8_t>(s);
      break;
    case 0x607A:
      p.target_position = s;
      break;
    case 0x607D:
      if (address.subindex == 1) {
        p.position_limit_min = s;
      } else {
        p.position_limit_max = s;
      }
      break;
    case 0x607F:
    case 0x6081:
    case 0x6083:
    case 0x6084:
    case 0x6085:
      if (u == 0) return kAbortInvalidValue;
      if (address.index == 0x607F) p.max_profile_velocity = u;
      if (address.index == 0x6081) p.profile_velocity = u;
      if (address.index == 0x6083) p.profile_acceleration = u;
      if (address.index == 0x6084) p.profile_deceleration = u;
      if (address.index == 0x6085) p.quick_stop_deceleration = u;
      break;
    case 0x60FF:
      p.target_velocity = s;
      break;
    default:
      return kAbortReadOnly;
  }
  update_statusword();
  return 0;
}

}  // namespace react::canopen
