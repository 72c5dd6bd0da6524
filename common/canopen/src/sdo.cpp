#include "react/canopen/sdo.hpp"

#include "bytes.hpp"

namespace react::canopen {
namespace {

// Command specifier field (bits 7..5 of byte 0), CiA 301 7.2.4.3.
constexpr std::uint8_t kSpecifierMask = 0xE0;
constexpr std::uint8_t kClientDownload = 0x20;  // ccs 1: initiate download
constexpr std::uint8_t kClientUpload = 0x40;    // ccs 2: initiate upload
constexpr std::uint8_t kServerUpload = 0x40;    // scs 2: initiate upload response
constexpr std::uint8_t kServerDownload = 0x60;  // scs 3: initiate download response
constexpr std::uint8_t kAbort = 0x80;           // cs 4: abort transfer
// Initiate flags: bit 4 reserved, bits 3..2 n (bytes without data), bit 1 e (expedited), bit 0 s
// (size indicated).
constexpr std::uint8_t kReservedBit = 0x10;
constexpr std::uint8_t kExpedited = 0x02;
constexpr std::uint8_t kSizeIndicated = 0x01;

std::string_view specifier_name(std::uint8_t byte0, bool from_client) {
  switch (byte0 >> 5) {
    case 0:
      return from_client ? "download segment" : "upload segment response";
    case 1:
      return from_client ? "initiate download" : "download segment response";
    case 2:
      return from_client ? "initiate upload" : "initiate upload response";
    case 3:
      return from_client ? "upload segment" : "initiate download response";
    case 4:
      return "abort";
    case 5:
      return from_client ? "block upload" : "block download response";
    case 6:
      return from_client ? "block download" : "block upload response";
    default:
      return "reserved command specifier 7";
  }
}

ObjectAddress address_of(const can::CanFrame& frame) {
  return ObjectAddress{detail::get_u16(frame, 1), frame.data[3]};
}

void put_address(can::CanFrame& frame, ObjectAddress address) {
  detail::put_u16(frame, 1, address.index);
  frame.data[3] = address.subindex;
}

// The expedited initiate byte for `size` data bytes.
std::uint8_t expedited_byte(std::uint8_t specifier, std::uint8_t size) {
  return static_cast<std::uint8_t>(specifier | (4 - size) << 2 | kExpedited | kSizeIndicated);
}

// Data of an expedited initiate frame whose byte 0 has e = 1.
SdoData expedited_data(const can::CanFrame& frame, bool& size_indicated) {
  SdoData data;
  size_indicated = (frame.data[0] & kSizeIndicated) != 0;
  data.size = size_indicated ? static_cast<std::uint8_t>(4 - ((frame.data[0] >> 2) & 0x3)) : 4;
  for (std::size_t i = 0; i < data.size; ++i) data.bytes[i] = frame.data[4 + i];
  return data;
}

Result<bool> check_data(const SdoData& data, const char* what) {
  if (data.size < 1 || data.size > 4) {
    return react::Error{std::string(what) + ": expedited data must be 1..4 bytes, got " +
                        std::to_string(data.size)};
  }
  return true;
}

}  // namespace

std::string to_string(ObjectAddress address) {
  return hex(address.index, 4) + ":" + hex(address.subindex, 2).substr(2);
}

std::string_view describe_abort(std::uint32_t code) {
  switch (code) {
    case kAbortToggleBit:
      return "toggle bit not alternated";
    case kAbortTimeout:
      return "SDO protocol timed out";
    case kAbortCommandSpecifier:
      return "client/server command specifier not valid or unknown";
    case 0x05040002:
      return "invalid block size";
    case 0x05040003:
      return "invalid sequence number";
    case 0x05040004:
      return "CRC error";
    case kAbortOutOfMemory:
      return "out of memory";
    case kAbortUnsupportedAccess:
      return "unsupported access to an object";
    case kAbortWriteOnly:
      return "attempt to read a write only object";
    case kAbortReadOnly:
      return "attempt to write a read only object";
    case kAbortNoObject:
      return "object does not exist in the object dictionary";
    case kAbortNotMappable:
      return "object cannot be mapped to the PDO";
    case 0x06040042:
      return "the number and length of the objects to be mapped would exceed PDO length";
    case kAbortParameterIncompatible:
      return "general parameter incompatibility";
    case 0x06040047:
      return "general internal incompatibility in the device";
    case kAbortHardware:
      return "access failed due to a hardware error";
    case kAbortLengthMismatch:
      return "data type does not match, length of service parameter does not match";
    case kAbortLengthTooHigh:
      return "data type does not match, length of service parameter too high";
    case kAbortLengthTooLow:
      return "data type does not match, length of service parameter too low";
    case kAbortNoSubindex:
      return "sub-index does not exist";
    case kAbortInvalidValue:
      return "invalid value for parameter (download only)";
    case kAbortValueTooHigh:
      return "value of parameter written too high (download only)";
    case kAbortValueTooLow:
      return "value of parameter written too low (download only)";
    case 0x06090036:
      return "maximum value is less than minimum value";
    case 0x060A0023:
      return "resource not available: SDO connection";
    case kAbortGeneral:
      return "general error";
    case kAbortCannotStore:
      return "data cannot be transferred or stored to the application";
    case kAbortLocalControl:
      return "data cannot be transferred or stored to the application because of local control";
    case kAbortDeviceState:
      return "data cannot be transferred or stored to the application because of the present "
             "device state";
    case 0x08000023:
      return "object dictionary dynamic generation fails or no object dictionary is present";
    case 0x08000024:
      return "no data available";
    default:
      return "unknown abort code";
  }
}

std::string abort_text(std::uint32_t code) {
  return hex(code, 8) + " (" + std::string(describe_abort(code)) + ")";
}

SdoData SdoData::u8(std::uint8_t value) {
  SdoData data;
  data.bytes[0] = value;
  data.size = 1;
  return data;
}

SdoData SdoData::u16(std::uint16_t value) {
  SdoData data;
  data.bytes[0] = static_cast<std::uint8_t>(value & 0xFF);
  data.bytes[1] = static_cast<std::uint8_t>(value >> 8);
  data.size = 2;
  return data;
}

SdoData SdoData::u32(std::uint32_t value) {
  SdoData data;
  for (std::size_t i = 0; i < 4; ++i) {
    data.bytes[i] = static_cast<std::uint8_t>((value >> (8 * i)) & 0xFF);
  }
  data.size = 4;
  return data;
}

SdoData SdoData::i8(std::int8_t value) { return u8(static_cast<std::uint8_t>(value)); }
SdoData SdoData::i16(std::int16_t value) { return u16(static_cast<std::uint16_t>(value)); }
SdoData SdoData::i32(std::int32_t value) { return u32(static_cast<std::uint32_t>(value)); }

std::uint32_t SdoData::as_unsigned() const {
  std::uint32_t value = 0;
  for (std::size_t i = 0; i < size && i < 4; ++i) {
    value |= static_cast<std::uint32_t>(bytes[i]) << (8 * i);
  }
  return value;
}

std::int32_t SdoData::as_signed() const {
  const std::uint32_t value = as_unsigned();
  if (size == 0 || size >= 4) return static_cast<std::int32_t>(value);
  const std::uint32_t sign = 1U << (8 * size - 1);
  // Two's complement sign extension from `size` bytes.
  return static_cast<std::int32_t>((value ^ sign) - sign);
}

SdoRequest SdoRequest::download(NodeId node, ObjectAddress address, SdoData data) {
  SdoRequest request;
  request.node = node;
  request.kind = Kind::kDownload;
  request.address = address;
  request.data = data;
  return request;
}

SdoRequest SdoRequest::upload(NodeId node, ObjectAddress address) {
  SdoRequest request;
  request.node = node;
  request.kind = Kind::kUpload;
  request.address = address;
  return request;
}

SdoRequest SdoRequest::abort(NodeId node, ObjectAddress address, std::uint32_t code) {
  SdoRequest request;
  request.node = node;
  request.kind = Kind::kAbort;
  request.address = address;
  request.abort_code = code;
  return request;
}

SdoResponse SdoResponse::downloaded(NodeId node, ObjectAddress address) {
  SdoResponse response;
  response.node = node;
  response.kind = Kind::kDownloaded;
  response.address = address;
  return response;
}

SdoResponse SdoResponse::uploaded(NodeId node, ObjectAddress address, SdoData data) {
  SdoResponse response;
  response.node = node;
  response.kind = Kind::kUploaded;
  response.address = address;
  response.data = data;
  return response;
}

SdoResponse SdoResponse::abort(NodeId node, ObjectAddress address, std::uint32_t code) {
  SdoResponse response;
  response.node = node;
  response.kind = Kind::kAbort;
  response.address = address;
  response.abort_code = code;
  return response;
}

Result<can::CanFrame> encode(const SdoRequest& request) {
  if (auto ok = detail::check_encode_node(request.node, "SDO request"); !ok) return ok.error();
  can::CanFrame frame = detail::frame_of(kSdoRequestBase + request.node, 8);
  put_address(frame, request.address);
  switch (request.kind) {
    case SdoRequest::Kind::kDownload:
      if (auto ok = check_data(request.data, "SDO download"); !ok) return ok.error();
      frame.data[0] = expedited_byte(kClientDownload, request.data.size);
      for (std::size_t i = 0; i < request.data.size; ++i) frame.data[4 + i] = request.data.bytes[i];
      break;
    case SdoRequest::Kind::kUpload:
      frame.data[0] = kClientUpload;
      break;
    case SdoRequest::Kind::kAbort:
      frame.data[0] = kAbort;
      detail::put_u32(frame, 4, request.abort_code);
      break;
  }
  return frame;
}

Result<can::CanFrame> encode(const SdoResponse& response) {
  if (auto ok = detail::check_encode_node(response.node, "SDO response"); !ok) {
    return ok.error();
  }
  can::CanFrame frame = detail::frame_of(kSdoResponseBase + response.node, 8);
  put_address(frame, response.address);
  switch (response.kind) {
    case SdoResponse::Kind::kDownloaded:
      frame.data[0] = kServerDownload;
      break;
    case SdoResponse::Kind::kUploaded:
      if (auto ok = check_data(response.data, "SDO upload response"); !ok) return ok.error();
      frame.data[0] = expedited_byte(kServerUpload, response.data.size);
      for (std::size_t i = 0; i < response.data.size; ++i) {
        frame.data[4 + i] = response.data.bytes[i];
      }
      break;
    case SdoResponse::Kind::kAbort:
      frame.data[0] = kAbort;
      detail::put_u32(frame, 4, response.abort_code);
      break;
  }
  return frame;
}

Result<SdoRequest> decode_sdo_request(const can::CanFrame& frame) {
  auto node = detail::check_node_frame(frame, kSdoRequestBase, 8, "SDO request");
  if (!node) return node.error();
  const std::uint8_t byte0 = frame.data[0];
  SdoRequest request;
  request.node = *node;
  request.address = address_of(frame);
  switch (byte0 & kSpecifierMask) {
    case kClientDownload:
      if ((byte0 & kReservedBit) != 0) {
        return detail::error(frame, "SDO initiate download with reserved bit 4 set");
      }
      if ((byte0 & kExpedited) == 0) {
        return detail::error(frame,
                             "segmented SDO download: only expedited transfers (1..4 "
                             "bytes) are supported");
      }
      request.kind = SdoRequest::Kind::kDownload;
      request.data = expedited_data(frame, request.size_indicated);
      return request;
    case kClientUpload:
      if ((byte0 & ~kSpecifierMask) != 0) {
        return detail::error(frame,
                             "SDO initiate upload with reserved bits set in " + hex(byte0, 2));
      }
      request.kind = SdoRequest::Kind::kUpload;
      return request;
    case kAbort:
      if ((byte0 & ~kSpecifierMask) != 0) {
        return detail::error(frame, "SDO abort with reserved bits set in " + hex(byte0, 2));
      }
      request.kind = SdoRequest::Kind::kAbort;
      request.abort_code = detail::get_u32(frame, 4);
      return request;
    default:
      return detail::error(frame, "unsupported SDO client command specifier " + hex(byte0, 2) +
                                      " (" + std::string(specifier_name(byte0, true)) +
                                      "): only expedited transfers are supported");
  }
}

Result<SdoResponse> decode_sdo_response(const can::CanFrame& frame) {
  auto node = detail::check_node_frame(frame, kSdoResponseBase, 8, "SDO response");
  if (!node) return node.error();
  const std::uint8_t byte0 = frame.data[0];
  SdoResponse response;
  response.node = *node;
  response.address = address_of(frame);
  switch (byte0 & kSpecifierMask) {
    case kServerUpload:
      if ((byte0 & kReservedBit) != 0) {
        return detail::error(frame, "SDO upload response with reserved bit 4 set");
      }
      if ((byte0 & kExpedited) == 0) {
        return detail::error(frame,
                             "segmented SDO upload response: only expedited transfers "
                             "(1..4 bytes) are supported");
      }
      response.kind = SdoResponse::Kind::kUploaded;
      response.data = expedited_data(frame, response.size_indicated);
      return response;
    case kServerDownload:
      if (byte0 != kServerDownload) {
        return detail::error(frame,
                             "SDO download response must have byte 0 0x60, got " + hex(byte0, 2));
      }
      response.kind = SdoResponse::Kind::kDownloaded;
      return response;
    case kAbort:
      if (byte0 != kAbort) {
        return detail::error(frame, "SDO abort must have byte 0 0x80, got " + hex(byte0, 2));
      }
      response.kind = SdoResponse::Kind::kAbort;
      response.abort_code = detail::get_u32(frame, 4);
      return response;
    default:
      return detail::error(frame, "unsupported SDO server command specifier " + hex(byte0, 2) +
                                      " (" + std::string(specifier_name(byte0, false)) + ")");
  }
}

}  // namespace react::canopen
