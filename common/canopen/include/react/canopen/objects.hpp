#pragma once

#include <cstdint>

#include "react/canopen/sdo.hpp"

// The object dictionary entries this library reads and writes (CiA 301 communication profile
// area 0x1000..0x1FFF, CiA 402 drive profile 0x6000..). Sizes are the entry's data type.
namespace react::canopen::od {

// CiA 301.
inline constexpr ObjectAddress kDeviceType{0x1000, 0};              // u32, ro
inline constexpr ObjectAddress kErrorRegister{0x1001, 0};           // u8, ro
inline constexpr ObjectAddress kConsumerHeartbeatCount{0x1016, 0};  // u8, ro: entries
// u32: bits 23..16 the producer's node id, bits 15..0 its heartbeat time in ms (0: unused).
// Monitoring starts with the first heartbeat received from that node.
inline constexpr ObjectAddress kConsumerHeartbeat1{0x1016, 1};
inline constexpr ObjectAddress kProducerHeartbeatTime{0x1017, 0};  // u16 ms, 0: no heartbeat
inline constexpr ObjectAddress kErrorBehaviourCount{0x1029, 0};    // u8, ro
// u8: what a communication error (heartbeat event, bus-off) does to the NMT state while
// operational: 0 enter pre-operational (default), 1 no change, 2 enter stopped.
inline constexpr ObjectAddress kErrorBehaviourCommunication{0x1029, 1};
inline constexpr ObjectAddress kRpdo1Cob{0x1400, 1};               // u32 COB-ID, ro here
inline constexpr ObjectAddress kRpdo1TransmissionType{0x1400, 2};  // u8, ro here: 255
inline constexpr ObjectAddress kRpdo1MappingCount{0x1600, 0};      // u8 entries, ro here
inline constexpr ObjectAddress kRpdo1Mapping1{0x1600, 1};          // u32 index<<16|sub<<8|bits
inline constexpr ObjectAddress kRpdo1Mapping2{0x1600, 2};
inline constexpr ObjectAddress kTpdo1Cob{0x1800, 1};  // u32 COB-ID, ro here
// u8: 255 (default) event-driven (on change of the statusword, and on the event timer), 254 the
// same, manufacturer-specific; synchronous types are not supported by the virtual drive.
inline constexpr ObjectAddress kTpdo1TransmissionType{0x1800, 2};
inline constexpr ObjectAddress kTpdo1EventTimer{0x1800, 5};  // u16 ms, 0: change only
inline constexpr ObjectAddress kTpdo1MappingCount{0x1A00, 0};
inline constexpr ObjectAddress kTpdo1Mapping1{0x1A00, 1};
inline constexpr ObjectAddress kTpdo1Mapping2{0x1A00, 2};

// CiA 402.
// i16: what the drive does when the connection to the master is lost (heartbeat or life guard
// event, bus-off, NMT stopped, reset) while its power stage is on: 0 nothing, 1 fault signal
// (fault reaction, then Fault), 2 disable voltage, 3 quick stop.
inline constexpr ObjectAddress kAbortConnectionOption{0x6007, 0};
inline constexpr ObjectAddress kErrorCode{0x603F, 0};    // u16, ro: last error (EMCY code)
inline constexpr ObjectAddress kControlword{0x6040, 0};  // u16
inline constexpr ObjectAddress kStatusword{0x6041, 0};   // u16, ro
// i16: 0 disable drive function, 1 slow down on the slow-down ramp (0x6084) and 2 on the quick
// stop ramp (0x6085), both then Switch on disabled; 5 and 6 the same ramps, then stay in Quick
// stop active. Default 2.
inline constexpr ObjectAddress kQuickStopOption{0x605A, 0};
inline constexpr ObjectAddress kModesOfOperation{0x6060, 0};            // i8
inline constexpr ObjectAddress kModesOfOperationDisplay{0x6061, 0};     // i8, ro
inline constexpr ObjectAddress kPositionActual{0x6064, 0};              // i32 counts, ro
inline constexpr ObjectAddress kVelocityActual{0x606C, 0};              // i32 counts/s, ro
inline constexpr ObjectAddress kTargetPosition{0x607A, 0};              // i32 counts
inline constexpr ObjectAddress kSoftwarePositionLimitCount{0x607D, 0};  // u8, ro: 2
inline constexpr ObjectAddress kSoftwarePositionLimitMin{0x607D, 1};    // i32 counts
inline constexpr ObjectAddress kSoftwarePositionLimitMax{0x607D, 2};    // i32 counts
inline constexpr ObjectAddress kMaxProfileVelocity{0x607F, 0};          // u32 counts/s
inline constexpr ObjectAddress kProfileVelocity{0x6081, 0};             // u32 counts/s (pp)
inline constexpr ObjectAddress kProfileAcceleration{0x6083, 0};         // u32 counts/s^2
inline constexpr ObjectAddress kProfileDeceleration{0x6084, 0};         // u32 counts/s^2
inline constexpr ObjectAddress kQuickStopDeceleration{0x6085, 0};       // u32 counts/s^2
inline constexpr ObjectAddress kTargetVelocity{0x60FF, 0};              // i32 counts/s

// Modes of operation (0x6060/0x6061).
inline constexpr std::int8_t kModeProfilePosition = 1;
inline constexpr std::int8_t kModeProfileVelocity = 3;

// Device type (0x1000) of a CiA 402 servo drive: profile number 402 (0x0192) in the low word,
// "servo drive" (bit 17) in the additional information.
inline constexpr std::uint32_t kDeviceTypeServo402 = 0x00020192;

// One PDO mapping entry (0x1600/0x1A00 subindex 1..): index << 16 | subindex << 8 | bit length.
constexpr std::uint32_t mapping_entry(ObjectAddress address, std::uint8_t bits) {
  return static_cast<std::uint32_t>(address.index) << 16 |
         static_cast<std::uint32_t>(address.subindex) << 8 | bits;
}

}  // namespace react::canopen::od
