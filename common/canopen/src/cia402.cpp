#include "react/canopen/cia402.hpp"

namespace react::canopen {

std::string_view to_string(DriveState state) {
  switch (state) {
    case DriveState::kNotReadyToSwitchOn:
      return "not ready to switch on";
    case DriveState::kSwitchOnDisabled:
      return "switch on disabled";
    case DriveState::kReadyToSwitchOn:
      return "ready to switch on";
    case DriveState::kSwitchedOn:
      return "switched on";
    case DriveState::kOperationEnabled:
      return "operation enabled";
    case DriveState::kQuickStopActive:
      return "quick stop active";
    case DriveState::kFaultReactionActive:
      return "fault reaction active";
    case DriveState::kFault:
      return "fault";
  }
  return "unknown";
}

std::string_view to_string(DriveCommand command) {
  switch (command) {
    case DriveCommand::kNone:
      return "none";
    case DriveCommand::kShutdown:
      return "shutdown";
    case DriveCommand::kSwitchOn:
      return "switch on";
    case DriveCommand::kEnableOperation:
      return "enable operation";
    case DriveCommand::kDisableVoltage:
      return "disable voltage";
    case DriveCommand::kQuickStop:
      return "quick stop";
    case DriveCommand::kFaultReset:
      return "fault reset";
  }
  return "unknown";
}

std::string_view to_string(DriveGoal goal) {
  switch (goal) {
    case DriveGoal::kDisabled:
      return "disabled";
    case DriveGoal::kOperationEnabled:
      return "operation enabled";
    case DriveGoal::kQuickStop:
      return "quick stop";
  }
  return "unknown";
}

DriveState state_from_statusword(std::uint16_t sw) {
  // Two masks cover the table: states that do not care about bit 5 use 0x4F, the others 0x6F.
  switch (sw & 0x4F) {
    case 0x00:
      return DriveState::kNotReadyToSwitchOn;
    case 0x40:
      return DriveState::kSwitchOnDisabled;
    case 0x0F:
      return DriveState::kFaultReactionActive;
    case 0x08:
      return DriveState::kFault;
    default:
      break;
  }
  switch (sw & 0x6F) {
    case 0x21:
      return DriveState::kReadyToSwitchOn;
    case 0x23:
      return DriveState::kSwitchedOn;
    case 0x27:
      return DriveState::kOperationEnabled;
    case 0x07:
      return DriveState::kQuickStopActive;
    default:
      return DriveState::kNotReadyToSwitchOn;
  }
}

std::uint16_t statusword_bits(DriveState state) {
  using namespace statusword;
  switch (state) {
    case DriveState::kNotReadyToSwitchOn:
      return 0;
    case DriveState::kSwitchOnDisabled:
      return kSwitchOnDisabled;
    case DriveState::kReadyToSwitchOn:
      return kQuickStop | kReadyToSwitchOn;
    case DriveState::kSwitchedOn:
      return kQuickStop | kReadyToSwitchOn | kSwitchedOn;
    case DriveState::kOperationEnabled:
      return kQuickStop | kReadyToSwitchOn | kSwitchedOn | kOperationEnabled;
    case DriveState::kQuickStopActive:
      return kReadyToSwitchOn | kSwitchedOn | kOperationEnabled;
    case DriveState::kFaultReactionActive:
      return kFault | kReadyToSwitchOn | kSwitchedOn | kOperationEnabled;
    case DriveState::kFault:
      return kFault;
  }
  return 0;
}

DriveCommand decode_controlword(std::uint16_t cw, std::uint16_t previous) {
  using namespace controlword;
  if ((cw & kFaultReset) != 0) {
    // Only the edge counts; while bit 7 stays high the other bits mean nothing (every command
    // pattern of the standard has bit 7 clear).
    return (previous & kFaultReset) == 0 ? DriveCommand::kFaultReset : DriveCommand::kNone;
  }
  if ((cw & kEnableVoltage) == 0) return DriveCommand::kDisableVoltage;
  if ((cw & kQuickStop) == 0) return DriveCommand::kQuickStop;
  if ((cw & kSwitchOn) == 0) return DriveCommand::kShutdown;
  if ((cw & kEnableOperation) == 0) return DriveCommand::kSwitchOn;
  return DriveCommand::kEnableOperation;
}

bool valid_quick_stop_option(std::int16_t code) {
  return code == 0 || code == 1 || code == 2 || code == 5 || code == 6;
}

bool stays_in_quick_stop(QuickStopOption option) {
  return option == QuickStopOption::kSlowDownRampStay ||
         option == QuickStopOption::kQuickStopRampStay;
}

DriveTransition apply_command(DriveState state, DriveCommand command, QuickStopOption option) {
  using S = DriveState;
  using C = DriveCommand;
  const auto to = [](S next, int number) { return DriveTransition{next, number}; };
  const DriveTransition none{state, 0};
  switch (state) {
    case S::kNotReadyToSwitchOn:
    case S::kFaultReactionActive:
      return none;  // both end by themselves (transitions 1 and 14)
    case S::kSwitchOnDisabled:
      return command == C::kShutdown ? to(S::kReadyToSwitchOn, 2) : none;
    case S::kReadyToSwitchOn:
      switch (command) {
        case C::kSwitchOn:
          return to(S::kSwitchedOn, 3);
        case C::kEnableOperation:
          return to(S::kOperationEnabled, 4);  // 3 and 4 at once
        case C::kDisableVoltage:
        case C::kQuickStop:
          return to(S::kSwitchOnDisabled, 7);
        default:
          return none;
      }
    case S::kSwitchedOn:
      switch (command) {
        case C::kEnableOperation:
          return to(S::kOperationEnabled, 4);
        case C::kShutdown:
          return to(S::kReadyToSwitchOn, 6);
        case C::kDisableVoltage:
        case C::kQuickStop:
          return to(S::kSwitchOnDisabled, 10);
        default:
          return none;
      }
    case S::kOperationEnabled:
      switch (command) {
        case C::kSwitchOn:
          return to(S::kSwitchedOn, 5);
        case C::kShutdown:
          return to(S::kReadyToSwitchOn, 8);
        case C::kDisableVoltage:
          return to(S::kSwitchOnDisabled, 9);
        case C::kQuickStop:
          return to(S::kQuickStopActive, 11);
        default:
          return none;
      }
    case S::kQuickStopActive:
      if (command == C::kDisableVoltage) return to(S::kSwitchOnDisabled, 12);
      if (command == C::kEnableOperation && stays_in_quick_stop(option)) {
        return to(S::kOperationEnabled, 16);
      }
      return none;
    case S::kFault:
      return command == C::kFaultReset ? to(S::kSwitchOnDisabled, 15) : none;
  }
  return none;
}

DriveTransition DeviceStateMachine::go(DriveState next, int number) {
  if (next == state_) return DriveTransition{state_, 0};
  state_ = next;
  return DriveTransition{next, number};
}

DriveTransition DeviceStateMachine::initialised() {
  if (state_ != DriveState::kNotReadyToSwitchOn) return DriveTransition{state_, 0};
  return go(DriveState::kSwitchOnDisabled, 1);
}

DriveTransition DeviceStateMachine::on_controlword(std::uint16_t cw, QuickStopOption option) {
  const DriveCommand command = decode_controlword(cw, controlword_);
  controlword_ = cw;
  const DriveTransition transition = apply_command(state_, command, option);
  state_ = transition.next;
  return transition;
}

DriveTransition DeviceStateMachine::fault() {
  if (state_ == DriveState::kFault || state_ == DriveState::kFaultReactionActive) {
    return DriveTransition{state_, 0};
  }
  return go(DriveState::kFaultReactionActive, 13);
}

DriveTransition DeviceStateMachine::fault_reaction_done() {
  if (state_ != DriveState::kFaultReactionActive) return DriveTransition{state_, 0};
  return go(DriveState::kFault, 14);
}

DriveTransition DeviceStateMachine::quick_stop_done(QuickStopOption option) {
  if (state_ != DriveState::kQuickStopActive || stays_in_quick_stop(option)) {
    return DriveTransition{state_, 0};
  }
  return go(DriveState::kSwitchOnDisabled, 12);
}

DriveTransition DeviceStateMachine::apply(DriveCommand command, QuickStopOption option) {
  const DriveTransition transition = apply_command(state_, command, option);
  state_ = transition.next;
  return transition;
}

void DeviceStateMachine::reset() {
  state_ = DriveState::kNotReadyToSwitchOn;
  controlword_ = 0;
}

std::uint16_t master_controlword(DriveState state, DriveGoal goal, bool reset_fault,
                                 std::uint16_t previous) {
  using namespace controlword;
  switch (goal) {
    case DriveGoal::kQuickStop:
      return kCommandQuickStop;
    case DriveGoal::kDisabled:
      return kCommandShutdown;
    case DriveGoal::kOperationEnabled:
      break;
  }
  switch (state) {
    case DriveState::kNotReadyToSwitchOn:
    case DriveState::kFaultReactionActive:
      return kCommandDisableVoltage;  // wait: nothing a master sends matters here
    case DriveState::kSwitchOnDisabled:
      return kCommandShutdown;
    case DriveState::kReadyToSwitchOn:
      return kCommandSwitchOn;
    case DriveState::kSwitchedOn:
    case DriveState::kOperationEnabled:
    case DriveState::kQuickStopActive:
      return kCommandEnableOperation;
    case DriveState::kFault:
      if (reset_fault && (previous & kFaultReset) == 0) return kCommandFaultReset;
      return kCommandDisableVoltage;
  }
  return kCommandDisableVoltage;
}

bool goal_reached(DriveState state, DriveGoal goal) {
  switch (goal) {
    case DriveGoal::kOperationEnabled:
      return state == DriveState::kOperationEnabled;
    case DriveGoal::kQuickStop:
      return state == DriveState::kQuickStopActive || state == DriveState::kSwitchOnDisabled ||
             state == DriveState::kFault;
    case DriveGoal::kDisabled:
      return state == DriveState::kReadyToSwitchOn || state == DriveState::kSwitchOnDisabled ||
             state == DriveState::kNotReadyToSwitchOn || state == DriveState::kFault;
  }
  return false;
}

SetPointHandshake::Output SetPointHandshake::next(std::int32_t desired,
                                                  std::uint16_t last_statusword) {
  using namespace controlword;
  const bool acknowledged = (last_statusword & statusword::kSetPointAcknowledge) != 0;
  Output out;
  out.bits = kChangeSetImmediately;
  if (pending_) {
    if (acknowledged) {
      // Taken: drop bit 4 so the drive can clear bit 12 and take the next one.
      pending_ = false;
      has_accepted_ = true;
      accepted_ = in_flight_;
      out.target = desired;
      return out;
    }
    // Keep bit 4 high with the same target until the drive acknowledges it.
    out.bits |= kNewSetPoint;
    out.target = in_flight_;
    return out;
  }
  out.target = desired;
  if (!acknowledged && (!has_accepted_ || desired != accepted_)) {
    pending_ = true;
    in_flight_ = desired;
    out.bits |= kNewSetPoint;
  }
  return out;
}

void SetPointHandshake::reset() {
  pending_ = false;
  has_accepted_ = false;
  accepted_ = 0;
  in_flight_ = 0;
}

}  // namespace react::canopen
