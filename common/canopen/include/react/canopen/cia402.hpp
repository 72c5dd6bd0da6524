#pragma once

#include <cstdint>
#include <string_view>

// The CiA 402 drive state machine ("power drive system finite state automaton", CiA 402-2
// Figure 5), pure: the device side (what a controlword does to a drive, how the statusword
// encodes its state) and the master side (which controlword moves a drive toward the state it
// should be in). Transition numbers below are the standard's.
//
//            Not ready to switch on --1--> Switch on disabled <--7,9,10,12-- (disable voltage)
//   (fault) 13 -> Fault reaction active --14--> Fault --15 (fault reset)--> Switch on disabled
//   Switch on disabled --2 shutdown--> Ready to switch on --3 switch on--> Switched on
//   Switched on --4 enable operation--> Operation enabled --11 quick stop--> Quick stop active
//   Operation enabled --5 disable operation--> Switched on, --8 shutdown--> Ready to switch on
//   Quick stop active --16 enable operation--> Operation enabled (quick stop options 5..8 only)
namespace react::canopen {

enum class DriveState : std::uint8_t {
  kNotReadyToSwitchOn,
  kSwitchOnDisabled,
  kReadyToSwitchOn,
  kSwitchedOn,
  kOperationEnabled,
  kQuickStopActive,
  kFaultReactionActive,
  kFault,
};

std::string_view to_string(DriveState state);

// Statusword 0x6041 bits.
namespace statusword {
inline constexpr std::uint16_t kReadyToSwitchOn = 1U << 0;
inline constexpr std::uint16_t kSwitchedOn = 1U << 1;
inline constexpr std::uint16_t kOperationEnabled = 1U << 2;
inline constexpr std::uint16_t kFault = 1U << 3;
inline constexpr std::uint16_t kVoltageEnabled = 1U << 4;
inline constexpr std::uint16_t kQuickStop = 1U << 5;  // 0 while a quick stop is active
inline constexpr std::uint16_t kSwitchOnDisabled = 1U << 6;
inline constexpr std::uint16_t kWarning = 1U << 7;
inline constexpr std::uint16_t kRemote = 1U << 9;  // the controlword is in charge
inline constexpr std::uint16_t kTargetReached = 1U << 10;
inline constexpr std::uint16_t kInternalLimitActive = 1U << 11;
// Bits 12 and 13 depend on the mode: profile velocity 12 = speed is zero, 13 = max slippage;
// profile position 12 = set-point acknowledge, 13 = following error.
inline constexpr std::uint16_t kSpeedZero = 1U << 12;
inline constexpr std::uint16_t kSetPointAcknowledge = 1U << 12;
inline constexpr std::uint16_t kFollowingError = 1U << 13;
}  // namespace statusword

// Controlword 0x6040 bits and the state machine commands (bits 7 and 3..0).
namespace controlword {
inline constexpr std::uint16_t kSwitchOn = 1U << 0;
inline constexpr std::uint16_t kEnableVoltage = 1U << 1;
inline constexpr std::uint16_t kQuickStop = 1U << 2;  // 0 requests a quick stop
inline constexpr std::uint16_t kEnableOperation = 1U << 3;
// Profile position mode: a rising edge takes the target position as the new set-point; with
// "change set immediately" it replaces the running one at once; bit 6 makes it relative.
inline constexpr std::uint16_t kNewSetPoint = 1U << 4;
inline constexpr std::uint16_t kChangeSetImmediately = 1U << 5;
inline constexpr std::uint16_t kRelative = 1U << 6;
inline constexpr std::uint16_t kFaultReset = 1U << 7;  // acts on the rising edge
inline constexpr std::uint16_t kHalt = 1U << 8;

inline constexpr std::uint16_t kCommandShutdown = 0x0006;         // transitions 2, 6, 8
inline constexpr std::uint16_t kCommandSwitchOn = 0x0007;         // 3; as disable operation: 5
inline constexpr std::uint16_t kCommandEnableOperation = 0x000F;  // 4, 16 (and 3 + 4)
inline constexpr std::uint16_t kCommandDisableVoltage = 0x0000;   // 7, 9, 10, 12
inline constexpr std::uint16_t kCommandQuickStop = 0x0002;        // 7, 10, 11
inline constexpr std::uint16_t kCommandFaultReset = 0x0080;       // 15, on the rising edge
// The bits that make the command; the rest are mode-specific or halt.
inline constexpr std::uint16_t kCommandMask = 0x008F;
}  // namespace controlword

// The state a statusword reports, by the standard's bit patterns (bits 6, 5, 3..0):
//   x0xx 0000 not ready to switch on    x1xx 0000 switch on disabled
//   x01x 0001 ready to switch on        x01x 0011 switched on
//   x01x 0111 operation enabled         x00x 0111 quick stop active
//   x0xx 1111 fault reaction active     x0xx 1000 fault
// Patterns the standard does not define (e.g. x1xx 0111) are reported as not ready to switch
// on, the state in which a master may do nothing.
DriveState state_from_statusword(std::uint16_t statusword);

// The state bits (6, 5, 3..0) a drive in `state` reports; other bits are the caller's.
std::uint16_t statusword_bits(DriveState state);

// What a controlword asks of the state machine (bits 7 and 3..0 only).
enum class DriveCommand : std::uint8_t {
  kNone,             // nothing: bit 7 still high after a fault reset edge
  kShutdown,         // 0xxx x110
  kSwitchOn,         // 0xxx 0111: switch on, or disable operation from operation enabled
  kEnableOperation,  // 0xxx 1111
  kDisableVoltage,   // 0xxx xx0x
  kQuickStop,        // 0xxx x01x
  kFaultReset,       // bit 7 rising from `previous` to `controlword`
};

std::string_view to_string(DriveCommand command);

DriveCommand decode_controlword(std::uint16_t controlword, std::uint16_t previous);

// Quick stop option code 0x605A: how a quick stop ends (CiA 402 6.5.5; 3, 4, 7, 8, the current
// and voltage limit variants, are not modelled).
enum class QuickStopOption : std::int16_t {
  kDisableDrive = 0,       // power off at once, the motor coasts; then switch on disabled
  kSlowDownRamp = 1,       // profile deceleration 0x6084, then switch on disabled
  kQuickStopRamp = 2,      // quick stop deceleration 0x6085, then switch on disabled (default)
  kSlowDownRampStay = 5,   // 0x6084, then stay in quick stop active
  kQuickStopRampStay = 6,  // 0x6085, then stay in quick stop active
};

bool valid_quick_stop_option(std::int16_t code);
// Whether a drive stays in quick stop active after stopping (and may return with transition 16).
bool stays_in_quick_stop(QuickStopOption option);

// One step of the device's state machine.
struct DriveTransition {
  DriveState next = DriveState::kNotReadyToSwitchOn;
  int number = 0;  // the standard's transition number; 0 if the state did not change

  bool operator==(const DriveTransition&) const = default;
};

// What `command` does to a drive in `state`. Commands that do not apply in a state leave it
// unchanged (number 0). Enable operation in ready to switch on goes through 3 and 4 at once
// (reported as 4).
DriveTransition apply_command(DriveState state, DriveCommand command, QuickStopOption option);

// The device side: the state, the last controlword (for the fault reset edge) and the events
// that are not commands. Pure; the virtual drive owns one and reacts to its transitions.
class DeviceStateMachine {
 public:
  DriveState state() const { return state_; }
  std::uint16_t controlword() const { return controlword_; }

  // Initialisation finished: not ready to switch on -> switch on disabled (1).
  DriveTransition initialised();
  // A new controlword (RPDO or SDO write of 0x6040).
  DriveTransition on_controlword(std::uint16_t controlword, QuickStopOption option);
  // A fault occurred: -> fault reaction active (13), unless already there or in fault.
  DriveTransition fault();
  // The fault reaction finished (the motor stopped): -> fault (14).
  DriveTransition fault_reaction_done();
  // A quick stop finished (the motor stopped): -> switch on disabled (12) unless `option` stays.
  DriveTransition quick_stop_done(QuickStopOption option);
  // A command from inside the drive rather than the controlword (abort connection option 2
  // disables voltage, option 3 quick-stops): the same transitions, the controlword untouched.
  DriveTransition apply(DriveCommand command, QuickStopOption option);
  // Back to not ready to switch on (NMT reset node).
  void reset();

 private:
  DriveTransition go(DriveState next, int number);

  DriveState state_ = DriveState::kNotReadyToSwitchOn;
  std::uint16_t controlword_ = 0;
};

// What the master wants a drive to be in.
enum class DriveGoal : std::uint8_t {
  kDisabled,          // power stage off: shutdown (0x06), the drive rests in ready to switch on
  kOperationEnabled,  // running
  kQuickStop,         // quick stop (0x02), held until the goal changes
};

std::string_view to_string(DriveGoal goal);

// The master side: the controlword (bits 7 and 3..0) that moves a drive in `state` one step
// toward `goal`, given the controlword sent before (`previous`, for the fault reset edge):
//   operation enabled: 0x06 from switch on disabled, 0x07 from ready to switch on, 0x0F from
//     switched on, operation enabled and quick stop active (transition 16 where the drive allows
//     it; otherwise it ends its quick stop in switch on disabled and goes on from there);
//     0x00 while not ready or in fault reaction; in fault 0x00, or with `reset_fault` a fault
//     reset edge: 0x80 if bit 7 of `previous` was clear, else 0x00 (so the next can rise).
//   quick stop: 0x02 in every state (transitions 7, 10, 11; no effect where none applies).
//   disabled: 0x06 (transitions 2, 6, 8; quick stop active and fault stay where they are).
std::uint16_t master_controlword(DriveState state, DriveGoal goal, bool reset_fault,
                                 std::uint16_t previous);

// Whether a drive in `state` is where `goal` wants it.
bool goal_reached(DriveState state, DriveGoal goal);

// The master side of the profile position set-point handshake. The drive takes the target
// position on a rising edge of controlword bit 4 (new set-point) and acknowledges with
// statusword bit 12 (set-point acknowledge); the master then clears bit 4, the drive clears bit
// 12, and the next set-point may follow. Bit 5 (change set immediately) is always set, so each
// new target replaces the running one (single set-point method). Pure: the driver calls next()
// once per RPDO with the latest desired target and the last statusword received.
class SetPointHandshake {
 public:
  struct Output {
    std::uint16_t bits = 0;   // kNewSetPoint and kChangeSetImmediately as needed
    std::int32_t target = 0;  // the target position to send with them
  };

  Output next(std::int32_t desired, std::uint16_t last_statusword);
  // Forget everything (the drive left operation enabled): the next target goes out fresh.
  void reset();
  // The last target the drive acknowledged, if any.
  bool has_accepted() const { return has_accepted_; }
  std::int32_t accepted() const { return accepted_; }

 private:
  bool pending_ = false;  // bit 4 high, waiting for the acknowledge
  std::int32_t in_flight_ = 0;
  bool has_accepted_ = false;
  std::int32_t accepted_ = 0;
};

}  // namespace react::canopen
