#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <string_view>

#include "react/canopen/protocol.hpp"

// Emergency messages (CiA 301 7.2.7): a node reports an error the moment it occurs, and sends
// error code 0x0000 ("error reset or no error") when its errors are gone.
//
//   0x080 + node, DLC 8: error code (u16, little-endian), error register (0x1001, u8),
//   5 manufacturer-specific bytes.
namespace react::canopen {

// Error codes (CiA 301 Table 21, CiA 402 Table 3) this library sends or names exactly; others
// are described by their class (high byte).
inline constexpr std::uint16_t kEmcyNoError = 0x0000;  // error reset or no error
inline constexpr std::uint16_t kEmcyGeneric = 0x1000;
inline constexpr std::uint16_t kEmcyOverCurrent = 0x2310;   // continuous over-current
inline constexpr std::uint16_t kEmcyShortCircuit = 0x2320;  // short circuit/earth leakage
inline constexpr std::uint16_t kEmcyDcLinkOverVoltage = 0x3210;
inline constexpr std::uint16_t kEmcyDcLinkUnderVoltage = 0x3220;
inline constexpr std::uint16_t kEmcyDriveTemperature = 0x4310;  // excess drive temperature
inline constexpr std::uint16_t kEmcyMotorTemperature = 0x4410;  // excess motor temperature
inline constexpr std::uint16_t kEmcyEncoder = 0x7305;           // incremental sensor 1 fault
inline constexpr std::uint16_t kEmcyHeartbeat = 0x8130;         // life guard or heartbeat error
inline constexpr std::uint16_t kEmcyBusOffRecovered = 0x8140;   // recovered from bus-off
inline constexpr std::uint16_t kEmcyFollowingError = 0x8611;

// Error register bits (object 0x1001, CiA 301 7.5.2.2).
inline constexpr std::uint8_t kErrorRegisterGeneric = 0x01;
inline constexpr std::uint8_t kErrorRegisterCurrent = 0x02;
inline constexpr std::uint8_t kErrorRegisterVoltage = 0x04;
inline constexpr std::uint8_t kErrorRegisterTemperature = 0x08;
inline constexpr std::uint8_t kErrorRegisterCommunication = 0x10;
inline constexpr std::uint8_t kErrorRegisterProfile = 0x20;  // device profile specific
inline constexpr std::uint8_t kErrorRegisterManufacturer = 0x80;

// "continuous over-current", "heartbeat or life guard error", "current (class 0x2000)", ...
std::string describe_emcy_code(std::uint16_t code);
// The register bits that belong with `code` (generic always, plus its class's bit); for 0x0000,
// no bit.
std::uint8_t error_register_for(std::uint16_t code);

struct Emergency {
  NodeId node = kMinNodeId;
  std::uint16_t error_code = kEmcyNoError;
  std::uint8_t error_register = 0;
  std::array<std::uint8_t, 5> vendor{};  // manufacturer-specific error field

  bool operator==(const Emergency&) const = default;
};

Result<can::CanFrame> encode(const Emergency& emergency);
// Errors: not a 0x081..0x0FF identifier (0x080 is SYNC), DLC != 8.
Result<Emergency> decode_emergency(const can::CanFrame& frame);

// "EMCY 0x2310 (continuous over-current), error register 0x03".
std::string describe(const Emergency& emergency);

}  // namespace react::canopen
