#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <string_view>

#include "react/canopen/protocol.hpp"

// Expedited SDO transfers (CiA 301 7.2.4.3): reading (upload) or writing (download) one object
// dictionary entry of at most 4 bytes in one request/response pair, and aborting a transfer.
// Requests go client -> server on 0x600 + server node, responses on 0x580 + server node; every
// SDO frame has DLC 8:
//
//   byte 0      command specifier (ccs/scs in bits 7..5, then n, e, s)
//   bytes 1..2  index, little-endian
//   byte 3      subindex
//   bytes 4..7  data (expedited), little-endian, or the abort code
//
// Segmented and block transfers are not part of this subset: a server answers them with abort
// 0x05040001, a client refuses such responses as malformed.
namespace react::canopen {

// One object dictionary entry.
struct ObjectAddress {
  std::uint16_t index = 0;
  std::uint8_t subindex = 0;

  bool operator==(const ObjectAddress&) const = default;
};

// "0x6060:00".
std::string to_string(ObjectAddress address);

// SDO abort codes (CiA 301 Table 22) this library sends or names.
inline constexpr std::uint32_t kAbortToggleBit = 0x05030000;         // toggle bit not alternated
inline constexpr std::uint32_t kAbortTimeout = 0x05040000;           // SDO protocol timed out
inline constexpr std::uint32_t kAbortCommandSpecifier = 0x05040001;  // unknown/invalid command
inline constexpr std::uint32_t kAbortOutOfMemory = 0x05040005;
inline constexpr std::uint32_t kAbortUnsupportedAccess = 0x06010000;
inline constexpr std::uint32_t kAbortWriteOnly = 0x06010001;  // read of a write-only object
inline constexpr std::uint32_t kAbortReadOnly = 0x06010002;   // write of a read-only object
inline constexpr std::uint32_t kAbortNoObject = 0x06020000;   // object does not exist
inline constexpr std::uint32_t kAbortNotMappable = 0x06040041;
inline constexpr std::uint32_t kAbortParameterIncompatible = 0x06040043;
inline constexpr std::uint32_t kAbortHardware = 0x06060000;
inline constexpr std::uint32_t kAbortLengthMismatch = 0x06070010;  // data type/length mismatch
inline constexpr std::uint32_t kAbortLengthTooHigh = 0x06070012;
inline constexpr std::uint32_t kAbortLengthTooLow = 0x06070013;
inline constexpr std::uint32_t kAbortNoSubindex = 0x06090011;    // subindex does not exist
inline constexpr std::uint32_t kAbortInvalidValue = 0x06090030;  // value range exceeded
inline constexpr std::uint32_t kAbortValueTooHigh = 0x06090031;
inline constexpr std::uint32_t kAbortValueTooLow = 0x06090032;
inline constexpr std::uint32_t kAbortGeneral = 0x08000000;
inline constexpr std::uint32_t kAbortCannotStore = 0x08000020;
inline constexpr std::uint32_t kAbortLocalControl = 0x08000021;
inline constexpr std::uint32_t kAbortDeviceState = 0x08000022;  // not in the present state

// "object does not exist in the object dictionary" etc.; "unknown abort code" otherwise.
std::string_view describe_abort(std::uint32_t code);
// "0x06020000 (object does not exist in the object dictionary)".
std::string abort_text(std::uint32_t code);

// The 1..4 data bytes of an expedited transfer, little-endian as on the wire.
struct SdoData {
  std::array<std::uint8_t, 4> bytes{};
  std::uint8_t size = 0;  // 1..4 in a valid transfer

  static SdoData u8(std::uint8_t value);
  static SdoData u16(std::uint16_t value);
  static SdoData u32(std::uint32_t value);
  static SdoData i8(std::int8_t value);
  static SdoData i16(std::int16_t value);
  static SdoData i32(std::int32_t value);

  // The value zero-extended (unsigned) or sign-extended from `size` bytes.
  std::uint32_t as_unsigned() const;
  std::int32_t as_signed() const;

  bool operator==(const SdoData&) const = default;
};

// A client request, as decoded by a server (or built by a client).
struct SdoRequest {
  enum class Kind : std::uint8_t {
    kDownload,  // initiate download, expedited: write `data` to `address`   (ccs 1)
    kUpload,    // initiate upload: read `address`                           (ccs 2)
    kAbort,     // abort transfer with `abort_code`                           (cs 4)
  };

  NodeId node = kMinNodeId;  // the server addressed (0x600 + node)
  Kind kind = Kind::kUpload;
  ObjectAddress address;
  SdoData data;                  // kDownload only
  bool size_indicated = true;    // kDownload: false when the client left s = 0 (4 bytes given)
  std::uint32_t abort_code = 0;  // kAbort only

  static SdoRequest download(NodeId node, ObjectAddress address, SdoData data);
  static SdoRequest upload(NodeId node, ObjectAddress address);
  static SdoRequest abort(NodeId node, ObjectAddress address, std::uint32_t code);

  bool operator==(const SdoRequest&) const = default;
};

// A server response, as decoded by a client (or built by a server).
struct SdoResponse {
  enum class Kind : std::uint8_t {
    kDownloaded,  // initiate download response: the write succeeded       (scs 3, 0x60)
    kUploaded,    // initiate upload response, expedited, with `data`        (scs 2)
    kAbort,       // abort transfer with `abort_code`                         (cs 4, 0x80)
  };

  NodeId node = kMinNodeId;  // the server answering (0x580 + node)
  Kind kind = Kind::kDownloaded;
  ObjectAddress address;
  SdoData data;                  // kUploaded only
  bool size_indicated = true;    // kUploaded: false when the server left s = 0 (4 bytes given)
  std::uint32_t abort_code = 0;  // kAbort only

  static SdoResponse downloaded(NodeId node, ObjectAddress address);
  static SdoResponse uploaded(NodeId node, ObjectAddress address, SdoData data);
  static SdoResponse abort(NodeId node, ObjectAddress address, std::uint32_t code);

  bool operator==(const SdoResponse&) const = default;
};

// Errors: invalid node, data size outside 1..4 for a download/upload.
Result<can::CanFrame> encode(const SdoRequest& request);
Result<can::CanFrame> encode(const SdoResponse& response);

// Errors: not a 0x601..0x67F identifier, DLC != 8, a command specifier outside the expedited
// subset (segments, block transfers, a segmented initiate with e = 0), reserved bits set.
Result<SdoRequest> decode_sdo_request(const can::CanFrame& frame);
// Errors: not a 0x581..0x5FF identifier, DLC != 8, an unknown or unsupported server command
// specifier (segmented upload response, segment or block responses), reserved bits set, a
// download response or abort with stray bits in byte 0.
Result<SdoResponse> decode_sdo_response(const can::CanFrame& frame);

}  // namespace react::canopen
