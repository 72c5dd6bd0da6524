// The CiA 402 state machine: statusword patterns, controlword commands, every transition of the
// device side, and the master side bringing a drive from any state to where it should be.

#include "react/canopen/cia402.hpp"

#include <gtest/gtest.h>

namespace react::canopen {
namespace {

using S = DriveState;
using C = DriveCommand;
constexpr QuickStopOption kOption = QuickStopOption::kQuickStopRamp;

const S kAllStates[] = {
    S::kNotReadyToSwitchOn, S::kSwitchOnDisabled, S::kReadyToSwitchOn,     S::kSwitchedOn,
    S::kOperationEnabled,   S::kQuickStopActive,  S::kFaultReactionActive, S::kFault};

TEST(Statusword, StandardPatterns) {
  // x0xx 0000, x1xx 0000, x01x 0001, x01x 0011, x01x 0111, x00x 0111, x0xx 1111, x0xx 1000
  EXPECT_EQ(state_from_statusword(0x0000), S::kNotReadyToSwitchOn);
  EXPECT_EQ(state_from_statusword(0x0040), S::kSwitchOnDisabled);
  EXPECT_EQ(state_from_statusword(0x0021), S::kReadyToSwitchOn);
  EXPECT_EQ(state_from_statusword(0x0023), S::kSwitchedOn);
  EXPECT_EQ(state_from_statusword(0x0027), S::kOperationEnabled);
  EXPECT_EQ(state_from_statusword(0x0007), S::kQuickStopActive);
  EXPECT_EQ(state_from_statusword(0x000F), S::kFaultReactionActive);
  EXPECT_EQ(state_from_statusword(0x0008), S::kFault);
  // Don't-care bits (voltage enabled, warning, remote, target reached, mode bits) change
  // nothing; neither does bit 5 where it is "x".
  EXPECT_EQ(state_from_statusword(0x0250), S::kSwitchOnDisabled);
  EXPECT_EQ(state_from_statusword(0x0270), S::kSwitchOnDisabled);
  EXPECT_EQ(state_from_statusword(0x0231), S::kReadyToSwitchOn);
  EXPECT_EQ(state_from_statusword(0x0233), S::kSwitchedOn);
  EXPECT_EQ(state_from_statusword(0x1637), S::kOperationEnabled);
  EXPECT_EQ(state_from_statusword(0x0617), S::kQuickStopActive);
  EXPECT_EQ(state_from_statusword(0x023F), S::kFaultReactionActive);
  EXPECT_EQ(state_from_statusword(0x02B8), S::kFault);
  EXPECT_EQ(state_from_statusword(0x0020), S::kNotReadyToSwitchOn);
  // Undefined patterns: not ready (a master does nothing there).
  EXPECT_EQ(state_from_statusword(0x0047), S::kNotReadyToSwitchOn);
  EXPECT_EQ(state_from_statusword(0x0001), S::kNotReadyToSwitchOn);
}

TEST(Statusword, EveryStateEncodesToItself) {
  for (const S state : kAllStates) {
    EXPECT_EQ(state_from_statusword(statusword_bits(state)), state) << to_string(state);
    // With every bit the state does not own set as well.
    const std::uint16_t others = static_cast<std::uint16_t>(~0x6FU) & 0xFFFF;
    const std::uint16_t x5 = (state == S::kNotReadyToSwitchOn || state == S::kSwitchOnDisabled ||
                              state == S::kFault || state == S::kFaultReactionActive)
                                 ? statusword::kQuickStop
                                 : 0;
    EXPECT_EQ(state_from_statusword(statusword_bits(state) | others | x5), state)
        << to_string(state);
  }
}

TEST(Controlword, Commands) {
  EXPECT_EQ(decode_controlword(controlword::kCommandShutdown, 0), C::kShutdown);
  EXPECT_EQ(decode_controlword(controlword::kCommandSwitchOn, 0), C::kSwitchOn);
  EXPECT_EQ(decode_controlword(controlword::kCommandEnableOperation, 0), C::kEnableOperation);
  EXPECT_EQ(decode_controlword(controlword::kCommandDisableVoltage, 0), C::kDisableVoltage);
  EXPECT_EQ(decode_controlword(controlword::kCommandQuickStop, 0), C::kQuickStop);
  EXPECT_EQ(decode_controlword(controlword::kCommandFaultReset, 0), C::kFaultReset);
  // The patterns' "x" bits: shutdown 0xxx x110 (0x0E), disable voltage 0xxx xx0x (0x0D, 0x05),
  // quick stop 0xxx x01x (0x0B, 0x03).
  EXPECT_EQ(decode_controlword(0x000E, 0), C::kShutdown);
  EXPECT_EQ(decode_controlword(0x000D, 0), C::kDisableVoltage);
  EXPECT_EQ(decode_controlword(0x0005, 0), C::kDisableVoltage);
  EXPECT_EQ(decode_controlword(0x000B, 0), C::kQuickStop);
  EXPECT_EQ(decode_controlword(0x0003, 0), C::kQuickStop);
  // Mode bits and halt do not change the command.
  EXPECT_EQ(decode_controlword(0x013F, 0), C::kEnableOperation);
  // Fault reset acts on the rising edge only; while bit 7 stays high nothing is commanded.
  EXPECT_EQ(decode_controlword(0x0080, 0x0080), C::kNone);
  EXPECT_EQ(decode_controlword(0x008F, 0x000F), C::kFaultReset);
  EXPECT_EQ(decode_controlword(0x008F, 0x008F), C::kNone);
}

TEST(DeviceSide, EveryTransitionOfTheStandard) {
  const auto t = [](S from, C command, QuickStopOption option = kOption) {
    return apply_command(from, command, option);
  };
  EXPECT_EQ(t(S::kSwitchOnDisabled, C::kShutdown), (DriveTransition{S::kReadyToSwitchOn, 2}));
  EXPECT_EQ(t(S::kReadyToSwitchOn, C::kSwitchOn), (DriveTransition{S::kSwitchedOn, 3}));
  EXPECT_EQ(t(S::kReadyToSwitchOn, C::kEnableOperation),
            (DriveTransition{S::kOperationEnabled, 4}));  // 3 + 4
  EXPECT_EQ(t(S::kSwitchedOn, C::kEnableOperation), (DriveTransition{S::kOperationEnabled, 4}));
  EXPECT_EQ(t(S::kOperationEnabled, C::kSwitchOn), (DriveTransition{S::kSwitchedOn, 5}));
  EXPECT_EQ(t(S::kSwitchedOn, C::kShutdown), (DriveTransition{S::kReadyToSwitchOn, 6}));
  EXPECT_EQ(t(S::kReadyToSwitchOn, C::kQuickStop), (DriveTransition{S::kSwitchOnDisabled, 7}));
  EXPECT_EQ(t(S::kReadyToSwitchOn, C::kDisableVoltage), (DriveTransition{S::kSwitchOnDisabled, 7}));
  EXPECT_EQ(t(S::kOperationEnabled, C::kShutdown), (DriveTransition{S::kReadyToSwitchOn, 8}));
  EXPECT_EQ(t(S::kOperationEnabled, C::kDisableVoltage),
            (DriveTransition{S::kSwitchOnDisabled, 9}));
  EXPECT_EQ(t(S::kSwitchedOn, C::kDisableVoltage), (DriveTransition{S::kSwitchOnDisabled, 10}));
  EXPECT_EQ(t(S::kSwitchedOn, C::kQuickStop), (DriveTransition{S::kSwitchOnDisabled, 10}));
  EXPECT_EQ(t(S::kOperationEnabled, C::kQuickStop), (DriveTransition{S::kQuickStopActive, 11}));
  EXPECT_EQ(t(S::kQuickStopActive, C::kDisableVoltage),
            (DriveTransition{S::kSwitchOnDisabled, 12}));
  EXPECT_EQ(t(S::kFault, C::kFaultReset), (DriveTransition{S::kSwitchOnDisabled, 15}));
  // 16 only where the quick stop option stays in quick stop active (5, 6).
  EXPECT_EQ(t(S::kQuickStopActive, C::kEnableOperation, QuickStopOption::kQuickStopRampStay),
            (DriveTransition{S::kOperationEnabled, 16}));
  EXPECT_EQ(t(S::kQuickStopActive, C::kEnableOperation, QuickStopOption::kQuickStopRamp),
            (DriveTransition{S::kQuickStopActive, 0}));
}

TEST(DeviceSide, CommandsThatDoNotApplyLeaveTheStateAlone) {
  EXPECT_EQ(apply_command(S::kSwitchOnDisabled, C::kEnableOperation, kOption).number, 0);
  EXPECT_EQ(apply_command(S::kSwitchOnDisabled, C::kSwitchOn, kOption).number, 0);
  EXPECT_EQ(apply_command(S::kFault, C::kEnableOperation, kOption).number, 0);
  EXPECT_EQ(apply_command(S::kFault, C::kShutdown, kOption).number, 0);
  EXPECT_EQ(apply_command(S::kFaultReactionActive, C::kFaultReset, kOption).number, 0);
  EXPECT_EQ(apply_command(S::kNotReadyToSwitchOn, C::kShutdown, kOption).number, 0);
  EXPECT_EQ(apply_command(S::kOperationEnabled, C::kFaultReset, kOption).number, 0);
  EXPECT_EQ(apply_command(S::kQuickStopActive, C::kShutdown, kOption).number, 0);
}

TEST(DeviceSide, EventsThatAreNotCommands) {
  DeviceStateMachine machine;
  EXPECT_EQ(machine.state(), S::kNotReadyToSwitchOn);
  EXPECT_EQ(machine.initialised(), (DriveTransition{S::kSwitchOnDisabled, 1}));
  EXPECT_EQ(machine.on_controlword(0x06, kOption).number, 2);
  EXPECT_EQ(machine.on_controlword(0x0F, kOption).number, 4);
  EXPECT_EQ(machine.fault(), (DriveTransition{S::kFaultReactionActive, 13}));
  EXPECT_EQ(machine.fault().number, 0);  // already reacting
  EXPECT_EQ(machine.fault_reaction_done(), (DriveTransition{S::kFault, 14}));
  EXPECT_EQ(machine.fault().number, 0);  // already in fault
  EXPECT_EQ(machine.on_controlword(0x80, kOption), (DriveTransition{S::kSwitchOnDisabled, 15}));
  EXPECT_EQ(machine.on_controlword(0x80, kOption).number, 0);  // bit 7 held: no command
  EXPECT_EQ(machine.on_controlword(0x06, kOption).number, 2);
  EXPECT_EQ(machine.on_controlword(0x0F, kOption).number, 4);
  EXPECT_EQ(machine.on_controlword(0x02, kOption).number, 11);
  EXPECT_EQ(machine.quick_stop_done(QuickStopOption::kQuickStopRampStay).number, 0);
  EXPECT_EQ(machine.quick_stop_done(kOption), (DriveTransition{S::kSwitchOnDisabled, 12}));
  // From the inside (abort connection option 3): the controlword is not touched.
  machine.on_controlword(0x06, kOption);
  machine.on_controlword(0x0F, kOption);
  EXPECT_EQ(machine.apply(C::kQuickStop, kOption), (DriveTransition{S::kQuickStopActive, 11}));
  EXPECT_EQ(machine.controlword(), 0x0F);
  machine.reset();
  EXPECT_EQ(machine.state(), S::kNotReadyToSwitchOn);
}

TEST(DeviceSide, QuickStopOptionCodes) {
  for (const std::int16_t code : {0, 1, 2, 5, 6}) EXPECT_TRUE(valid_quick_stop_option(code));
  for (const std::int16_t code : {-1, 3, 4, 7, 8}) EXPECT_FALSE(valid_quick_stop_option(code));
  EXPECT_TRUE(stays_in_quick_stop(QuickStopOption::kSlowDownRampStay));
  EXPECT_FALSE(stays_in_quick_stop(QuickStopOption::kDisableDrive));
}

// A device machine put into `state` by the commands and events that lead there.
DeviceStateMachine machine_in(S state) {
  DeviceStateMachine machine;
  if (state == S::kNotReadyToSwitchOn) return machine;
  machine.initialised();
  const auto to = [&](std::uint16_t cw) { machine.on_controlword(cw, kOption); };
  switch (state) {
    case S::kReadyToSwitchOn:
      to(0x06);
      break;
    case S::kSwitchedOn:
      to(0x06);
      to(0x07);
      break;
    case S::kOperationEnabled:
      to(0x06);
      to(0x0F);
      break;
    case S::kQuickStopActive:
      to(0x06);
      to(0x0F);
      to(0x02);
      break;
    case S::kFaultReactionActive:
      machine.fault();
      break;
    case S::kFault:
      machine.fault();
      machine.fault_reaction_done();
      break;
    default:
      break;
  }
  EXPECT_EQ(machine.state(), state);
  return machine;
}

// Runs the master against a device from `start` until the goal is reached; the device finishes
// its quick stops and fault reactions (and initialisation) one step after they begin.
int steps_to_goal(S start, DriveGoal goal, bool reset_fault, QuickStopOption option = kOption) {
  DeviceStateMachine machine = machine_in(start);
  std::uint16_t previous = machine.controlword();
  for (int step = 1; step <= 10; ++step) {
    const std::uint16_t cw = master_controlword(machine.state(), goal, reset_fault, previous);
    previous = cw;
    machine.on_controlword(cw, option);
    if (goal_reached(machine.state(), goal)) return step;
    if (machine.state() == S::kQuickStopActive) machine.quick_stop_done(option);
    if (machine.state() == S::kFaultReactionActive) machine.fault_reaction_done();
    if (machine.state() == S::kNotReadyToSwitchOn) machine.initialised();
  }
  return -1;
}

TEST(MasterSide, ReachesOperationEnabledFromEveryState) {
  for (const S start : kAllStates) {
    const int steps = steps_to_goal(start, DriveGoal::kOperationEnabled, true);
    EXPECT_GT(steps, 0) << "from " << to_string(start);
    EXPECT_LE(steps, 5) << "from " << to_string(start);
  }
  // Shutdown, switch on, enable operation from switch on disabled.
  EXPECT_EQ(steps_to_goal(S::kSwitchOnDisabled, DriveGoal::kOperationEnabled, false), 3);
  EXPECT_EQ(steps_to_goal(S::kFault, DriveGoal::kOperationEnabled, true), 4);
  // Transition 16 where the quick stop option allows it.
  EXPECT_EQ(steps_to_goal(S::kQuickStopActive, DriveGoal::kOperationEnabled, false,
                          QuickStopOption::kQuickStopRampStay),
            1);
}

TEST(MasterSide, FaultStaysWithoutReset) {
  EXPECT_EQ(steps_to_goal(S::kFault, DriveGoal::kOperationEnabled, false), -1);
  EXPECT_EQ(master_controlword(S::kFault, DriveGoal::kOperationEnabled, false, 0x0F), 0x00);
  // With a reset: a rising edge of bit 7, then low again so that another edge can follow.
  EXPECT_EQ(master_controlword(S::kFault, DriveGoal::kOperationEnabled, true, 0x0F), 0x80);
  EXPECT_EQ(master_controlword(S::kFault, DriveGoal::kOperationEnabled, true, 0x80), 0x00);
}

TEST(MasterSide, ControlwordsTowardOperationEnabled) {
  const auto cw = [](S state) {
    return master_controlword(state, DriveGoal::kOperationEnabled, false, 0);
  };
  EXPECT_EQ(cw(S::kNotReadyToSwitchOn), 0x00);
  EXPECT_EQ(cw(S::kSwitchOnDisabled), 0x06);
  EXPECT_EQ(cw(S::kReadyToSwitchOn), 0x07);
  EXPECT_EQ(cw(S::kSwitchedOn), 0x0F);
  EXPECT_EQ(cw(S::kOperationEnabled), 0x0F);
  EXPECT_EQ(cw(S::kQuickStopActive), 0x0F);
  EXPECT_EQ(cw(S::kFaultReactionActive), 0x00);
}

TEST(MasterSide, QuickStopAndDisable) {
  for (const S start : kAllStates) {
    EXPECT_EQ(master_controlword(start, DriveGoal::kQuickStop, true, 0), 0x02);
    EXPECT_EQ(master_controlword(start, DriveGoal::kDisabled, true, 0), 0x06);
  }
  EXPECT_EQ(steps_to_goal(S::kOperationEnabled, DriveGoal::kQuickStop, false), 1);
  EXPECT_EQ(steps_to_goal(S::kSwitchedOn, DriveGoal::kQuickStop, false), 1);
  EXPECT_EQ(steps_to_goal(S::kOperationEnabled, DriveGoal::kDisabled, false), 1);
  EXPECT_TRUE(goal_reached(S::kQuickStopActive, DriveGoal::kQuickStop));
  EXPECT_TRUE(goal_reached(S::kSwitchOnDisabled, DriveGoal::kQuickStop));
  EXPECT_FALSE(goal_reached(S::kOperationEnabled, DriveGoal::kQuickStop));
  EXPECT_TRUE(goal_reached(S::kReadyToSwitchOn, DriveGoal::kDisabled));
  EXPECT_FALSE(goal_reached(S::kSwitchedOn, DriveGoal::kDisabled));
}

TEST(SetPointHandshake, OneEdgePerNewTarget) {
  using namespace controlword;
  SetPointHandshake handshake;
  // A first target: bit 4 rises (with bit 5, change set immediately).
  auto out = handshake.next(1000, 0x0237);
  EXPECT_EQ(out.bits, kNewSetPoint | kChangeSetImmediately);
  EXPECT_EQ(out.target, 1000);
  // Not yet acknowledged: keep bit 4 and the target it carries, whatever is wanted meanwhile.
  out = handshake.next(1200, 0x0237);
  EXPECT_EQ(out.bits, kNewSetPoint | kChangeSetImmediately);
  EXPECT_EQ(out.target, 1000);
  // Acknowledged (bit 12): drop bit 4.
  out = handshake.next(1200, 0x1237);
  EXPECT_EQ(out.bits, kChangeSetImmediately);
  EXPECT_TRUE(handshake.has_accepted());
  EXPECT_EQ(handshake.accepted(), 1000);
  // The drive has not cleared bit 12 yet: wait.
  out = handshake.next(1200, 0x1237);
  EXPECT_EQ(out.bits, kChangeSetImmediately);
  // Cleared: the newer target goes out with a new edge.
  out = handshake.next(1200, 0x0237);
  EXPECT_EQ(out.bits, kNewSetPoint | kChangeSetImmediately);
  EXPECT_EQ(out.target, 1200);
  out = handshake.next(1200, 0x1237);
  EXPECT_EQ(handshake.accepted(), 1200);
  // An unchanged target sends no new edge.
  out = handshake.next(1200, 0x0237);
  EXPECT_EQ(out.bits, kChangeSetImmediately);
  handshake.reset();
  EXPECT_FALSE(handshake.has_accepted());
  EXPECT_EQ(handshake.next(1200, 0x0237).bits, kNewSetPoint | kChangeSetImmediately);
}

}  // namespace
}  // namespace react::canopen
