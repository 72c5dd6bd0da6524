#pragma once

// The driver <-> virtual drive scenarios, written once and run over every transport:
// the in-memory loopback bus, react_can's user-space UDP bus (react_canopen_tests) and SocketCAN
// on vcan (react_canopen_vcan_tests). Each takes a factory for participants of a bus no other
// test uses. Measured numbers (simulated time) are printed as "[measured] ..." lines.

#include <gtest/gtest.h>

#include "rig.hpp"

namespace react::canopen::test::scenario {

// NMT reset, SDO configuration, NMT start and the 402 bring-up end in operation enabled, with
// the drives configured as the options say.
void bring_up_to_operation_enabled(const BusFactory& make);
// Speed and steering commands reach the drives (counts), and their feedback comes back (m/s,
// rad); commands beyond the limits are clamped.
void commands_reach_the_drives_and_feedback_comes_back(const BusFactory& make);
// The agent stalls entirely (no heartbeat, nothing): both drives stop within 200 ms of
// simulated time, fault with EMCY 0x8130, and come back after a fault reset.
void heartbeat_loss_stops_the_drives(const BusFactory& make);
// A drive fault (EMCY 0x2310) is reported; fault reset brings the drive back to operation
// enabled and the EMCY clears.
void fault_then_fault_reset_then_enabled(const BusFactory& make);
// An EMCY is reported with its code, register and the drive it came from.
void emcy_is_reported(const BusFactory& make);
// The control loop stops calling command(): the driver quick-stops both drives after
// command_timeout, and enable() brings them back.
void control_loop_stall_quick_stops(const BusFactory& make);

}  // namespace react::canopen::test::scenario

// One TEST per scenario in `suite`; `factory` is evaluated in each test.
#define REACT_CANOPEN_DRIVER_SCENARIOS(suite, factory)                                            \
  TEST(suite, BringUpToOperationEnabled) {                                                        \
    ::react::canopen::test::scenario::bring_up_to_operation_enabled(factory);                     \
  }                                                                                               \
  TEST(suite, CommandsReachTheDrivesAndFeedbackComesBack) {                                       \
    ::react::canopen::test::scenario::commands_reach_the_drives_and_feedback_comes_back(factory); \
  }                                                                                               \
  TEST(suite, HeartbeatLossStopsTheDrivesWithin200ms) {                                           \
    ::react::canopen::test::scenario::heartbeat_loss_stops_the_drives(factory);                   \
  }                                                                                               \
  TEST(suite, FaultThenFaultResetThenEnabled) {                                                   \
    ::react::canopen::test::scenario::fault_then_fault_reset_then_enabled(factory);               \
  }                                                                                               \
  TEST(suite, EmcyIsReported) { ::react::canopen::test::scenario::emcy_is_reported(factory); }    \
  TEST(suite, ControlLoopStallQuickStops) {                                                       \
    ::react::canopen::test::scenario::control_loop_stall_quick_stops(factory);                    \
  }
