#pragma once

#include <cstdint>
#include <string_view>

#include "react/canopen/objects.hpp"
#include "react/canopen/protocol.hpp"

// The two process data objects of a drive, with the fixed mapping this library uses:
//
//   RPDO1 0x200 + node, DLC 6: controlword 0x6040 (u16), then
//         target velocity 0x60FF (i32, traction) or target position 0x607A (i32, steering)
//   TPDO1 0x180 + node, DLC 6: statusword 0x6041 (u16), then
//         velocity actual 0x606C (i32, traction) or position actual 0x6064 (i32, steering)
//
// all little-endian. The layout is the same for both drives; which object the i32 is depends on
// the drive's kind (pdo_mapping()). The driver checks a drive's mapping entries (0x1600/0x1A00)
// over SDO before it relies on them.
namespace react::canopen {

// What a drive does in the robot, which fixes its mode of operation and PDO mapping.
enum class DriveKind : std::uint8_t {
  kTraction,  // profile velocity mode (3): target velocity 0x60FF, velocity actual 0x606C
  kSteering,  // profile position mode (1): target position 0x607A, position actual 0x6064
};

std::string_view to_string(DriveKind kind);

// The mode of operation (0x6060) a drive of `kind` runs in.
std::int8_t mode_of_operation(DriveKind kind);

// The mapping entries of RPDO1 and TPDO1 (0x1600/0x1A00 subindex 1 and 2) for `kind`.
struct PdoMapping {
  std::uint32_t rpdo1[2] = {0, 0};
  std::uint32_t tpdo1[2] = {0, 0};
};
PdoMapping pdo_mapping(DriveKind kind);

inline constexpr std::uint8_t kPdo1Dlc = 6;

// Master -> drive.
struct Rpdo1 {
  NodeId node = kMinNodeId;
  std::uint16_t controlword = 0;
  std::int32_t target = 0;  // target velocity [counts/s] or target position [counts]

  bool operator==(const Rpdo1&) const = default;
};

// Drive -> master.
struct Tpdo1 {
  NodeId node = kMinNodeId;
  std::uint16_t statusword = 0;
  std::int32_t actual = 0;  // velocity actual [counts/s] or position actual [counts]

  bool operator==(const Tpdo1&) const = default;
};

Result<can::CanFrame> encode(const Rpdo1& pdo);
Result<can::CanFrame> encode(const Tpdo1& pdo);
// Errors: another identifier, DLC != 6 (CiA 301 lets a receiver refuse a PDO shorter than its
// mapping; a longer one is refused too, the mapping being fixed).
Result<Rpdo1> decode_rpdo1(const can::CanFrame& frame);
Result<Tpdo1> decode_tpdo1(const can::CanFrame& frame);

}  // namespace react::canopen
