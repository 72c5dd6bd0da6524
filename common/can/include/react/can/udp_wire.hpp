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

// The datagram of the UDP bus: one frame per datagram, fixed size, network byte order.
//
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
// Anything else (other size, magic, version, flags, reserved byte, DLC, identifier, non-zero
// padding, an error frame with other flags, another DLC or no error class) is rejected with a
// reason; the bus counts it and goes on.
namespace react::can {

inline constexpr std::size_t kDatagramSize = 36;
inline constexpr std::uint8_t kDatagramVersion = 1;

struct Datagram {
  std::uint64_t bus_hash = 0;
  std::uint64_t sender = 0;
  CanFrame frame;  // a data or remote frame; unused (default) when `error` is set
  // Set: the datagram carries this error frame instead of `frame`.
  std::optional<ErrorFrame> error;

  bool operator==(const Datagram&) const = default;
};

// FNV-1a, 64 bit, of the bus name.
std::uint64_t bus_hash(std::string_view bus_name);

// An error frame the wire carries: classes 1..0x1FFFFFFF (the error class bits, no flag).
Result<bool> validate_error_frame(const ErrorFrame& frame);

// `datagram.frame` must be valid, or `datagram.error` valid (validate_error_frame) if set: the
// bus validates before encoding.
std::array<std::uint8_t, kDatagramSize> encode_datagram(const Datagram& datagram);
Result<Datagram> decode_datagram(std::span<const std::uint8_t> bytes);

}  // namespace react::can
