#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string_view>

#include "react/can/error.hpp"
#include "react/can/event.hpp"
#include "react/can/frame.hpp"

// The datagrams of the UDP bus, network byte order. Version 1 carries one frame (or an error
// frame) in a fixed size; version 2 carries 2..16 data or remote frames one sender sent at one
// instant (CanBus::send_batch), so that a driver's heartbeat and RPDOs of one cycle cost one
// datagram. A sender uses version 1 for a single frame, so a lone frame looks as it always did.
//
// Version 1 (36 bytes):
//   offset size  field
//        0    4  magic "RCAN"
//        4    1  version (1)
//        5    1  flags: bit 0 extended identifier, bit 1 remote frame, bit 2 error frame;
//                other bits 0
//        6    1  DLC 0..8
//        7    1  reserved, 0
//        8    8  bus hash: FNV-1a 64 of the bus name (buses sharing a port ignore each other)
//       16    8  sender id: random per bus object (a participant skips its own frames)
//       24    4  identifier (bare, <= 0x7FF or <= 0x1FFFFFFF)
//       28    8  data; bytes past the DLC (all of them for a remote frame) are 0
//
// An error frame is carried as SocketCAN carries it: flags exactly "error" (bit 2 alone), the
// error classes in the identifier (CAN_ERR_* bits without CAN_ERR_FLAG, 1..0x1FFFFFFF), DLC 8
// (CAN_ERR_DLC) and the 8 data bytes of linux/can/error.h. Receivers decode it with
// decode_error_frame into bus events and state changes. Version 1 decoders that predate it
// reject such datagrams (unknown flag), so old and new participants never misread each other.
//
// Version 2 (24 + 16 n bytes, n = 2..16):
//        0    4  magic "RCAN"
//        4    1  version (2)
//        5    1  frame count n, 2..16
//        6    2  reserved, 0
//        8    8  bus hash, as in version 1
//       16    8  sender id, as in version 1 (the same offset: the echo filter reads it there)
//       24  16n  n frame records, in the order sent:
//                  +0  1  flags: bit 0 extended identifier, bit 1 remote frame; other bits 0
//                         (error frames travel in version 1 only)
//                  +1  1  DLC 0..8
//                  +2  2  reserved, 0
//                  +4  4  identifier
//                  +8  8  data, bytes past the DLC 0
// A version 1 decoder rejects it (version), so a participant that predates batches counts
// them as malformed instead of misreading them.
//
// Anything else (other size, magic, version, count, flags, reserved bytes, DLC, identifier,
// non-zero padding, an error frame with other flags, another DLC or no error class) is rejected
// with a reason naming the field (and the record, in version 2); the bus counts it and goes on.
namespace react::can {

inline constexpr std::size_t kDatagramSize = 36;  // version 1
inline constexpr std::uint8_t kDatagramVersion = 1;
inline constexpr std::uint8_t kBatchDatagramVersion = 2;
inline constexpr std::size_t kBatchHeaderSize = 24;
inline constexpr std::size_t kBatchRecordSize = 16;
inline constexpr std::size_t kMaxDatagramSize =
    kBatchHeaderSize + FrameBatch::kCapacity * kBatchRecordSize;

struct Datagram {
  std::uint64_t bus_hash = 0;
  std::uint64_t sender = 0;
  // The data or remote frames, in order: one (version 1) or 2..16 (version 2); empty when
  // `error` is set.
  FrameBatch frames;
  // Set: the datagram carries this error frame (version 1) instead of frames.
  std::optional<ErrorFrame> error;

  bool operator==(const Datagram&) const = default;
};

// An encoded datagram: bytes[0..size).
struct EncodedDatagram {
  std::array<std::uint8_t, kMaxDatagramSize> bytes{};
  std::size_t size = 0;

  std::span<const std::uint8_t> view() const { return {bytes.data(), size}; }
};

// FNV-1a, 64 bit, of the bus name.
std::uint64_t bus_hash(std::string_view bus_name);

// An error frame the wire carries: classes 1..0x1FFFFFFF (the error class bits, no flag).
Result<bool> validate_error_frame(const ErrorFrame& frame);

// `datagram` must hold a valid error frame (validate_error_frame), or 1..16 valid frames and no
// error: the bus validates before encoding. One frame or an error frame gives version 1, more
// frames version 2.
EncodedDatagram encode_datagram(const Datagram& datagram);
Result<Datagram> decode_datagram(std::span<const std::uint8_t> bytes);

}  // namespace react::can
