#pragma once

// Internal to react_canopen: little-endian fields of CANopen frames (CiA 301 7.1: every
// numerical value travels least significant byte first) and small frame helpers.

#include <cstddef>
#include <cstdint>
#include <string>

#include "react/can/frame.hpp"
#include "react/canopen/protocol.hpp"

namespace react::canopen::detail {

inline std::uint16_t get_u16(const can::CanFrame& frame, std::size_t at) {
  return static_cast<std::uint16_t>(frame.data[at] | frame.data[at + 1] << 8);
}

inline std::uint32_t get_u32(const can::CanFrame& frame, std::size_t at) {
  return static_cast<std::uint32_t>(frame.data[at]) |
         static_cast<std::uint32_t>(frame.data[at + 1]) << 8 |
         static_cast<std::uint32_t>(frame.data[at + 2]) << 16 |
         static_cast<std::uint32_t>(frame.data[at + 3]) << 24;
}

inline void put_u16(can::CanFrame& frame, std::size_t at, std::uint16_t value) {
  frame.data[at] = static_cast<std::uint8_t>(value & 0xFF);
  frame.data[at + 1] = static_cast<std::uint8_t>(value >> 8);
}

inline void put_u32(can::CanFrame& frame, std::size_t at, std::uint32_t value) {
  for (std::size_t i = 0; i < 4; ++i) {
    frame.data[at + i] = static_cast<std::uint8_t>((value >> (8 * i)) & 0xFF);
  }
}

// A standard data frame with `dlc` zero bytes.
inline can::CanFrame frame_of(std::uint32_t id, std::uint8_t dlc) {
  can::CanFrame frame;
  frame.id = id;
  frame.dlc = dlc;
  return frame;
}

// "frame 0x701#05: " for the start of a codec's error.
std::string frame_prefix(const can::CanFrame& frame);

inline react::Error error(const can::CanFrame& frame, const std::string& message) {
  return react::Error{frame_prefix(frame) + message};
}

// Checks a per-node identifier `base + node` and the DLC; the error names `what`.
Result<NodeId> check_node_frame(const can::CanFrame& frame, std::uint32_t base, std::uint8_t dlc,
                                const char* what);

inline Result<bool> check_encode_node(NodeId node, const char* what) {
  if (!valid_node_id(node)) {
    return react::Error{std::string(what) + ": node id " + std::to_string(node) +
                        " outside 1..127"};
  }
  return true;
}

}  // namespace react::canopen::detail
