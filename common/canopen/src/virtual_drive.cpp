#include "react/canopen/virtual_drive.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "react/canopen/emcy.hpp"
#include "react/canopen/nmt.hpp"
#include "react/canopen/objects.hpp"

namespace react::canopen {
namespace {

constexpr TimeNs kNsPerMs = 1'000'000;

const VirtualDriveOptions& checked(const VirtualDriveOptions& options) {
  if (auto ok = validate(options); !ok) throw std::invalid_argument(ok.error().message);
  return options;
}

MotorModel::Loop loop_of(DriveKind kind) {
  return kind == DriveKind::kTraction ? MotorModel::Loop::kVelocity : MotorModel::Loop::kPosition;
}

}  // namespace

std::string_view to_string(VirtualNmtState state) {
  switch (state) {
    case VirtualNmtState::kOff:
      return "off";
    case VirtualNmtState::kInitialising:
      return "initialising";
    case VirtualNmtState::kPreOperational:
      return "pre-operational";
    case VirtualNmtState::kOperational:
      return "operational";
    case VirtualNmtState::kStopped:
      return "stopped";
  }
  return "unknown";
}

Result<bool> validate(const VirtualDriveOptions& options) {
  const auto fail = [](const std::string& message) {
    return Result<bool>(react::Error{"virtual drive: " + message});
  };
  if (!valid_node_id(options.node)) {
    return fail("node " + std::to_string(options.node) + " outside 1..127");
  }
  if (!std::isfinite(options.time_constant) || options.time_constant < 0.0) {
    return fail("time_constant must be finite and >= 0");
  }
  if (options.boot_time < 0) return fail("boot_time must be >= 0");
  if (options.step <= 0) return fail("step must be > 0");
  if (!std::isfinite(options.initial_position)) return fail("initial_position must be finite");
  if (!(options.velocity_window > 0.0) || !(options.position_window > 0.0)) {
    return fail("velocity_window and position_window must be > 0");
  }
  const VirtualDriveParameters& p = options.defaults;
  if (!valid_quick_stop_option(p.quick_stop_option)) {
    return fail("defaults.quick_stop_option must be 0, 1, 2, 5 or 6");
  }
  if (p.abort_connection_option < 0 || p.abort_connection_option > 3) {
    return fail("defaults.abort_connection_option must be 0..3");
  }
  if (p.error_behaviour > 2) return fail("defaults.error_behaviour must be 0..2");
  if (p.profile_velocity == 0 || p.profile_acceleration == 0 || p.profile_deceleration == 0 ||
      p.quick_stop_deceleration == 0 || p.max_profile_velocity == 0) {
    return fail("default profile velocities, accelerations and decelerations must be > 0");
  }
  return true;
}

VirtualCia402Drive::VirtualCia402Drive(can::CanBus& bus, VirtualDriveOptions options)
    : bus_(bus),
      options_(checked(options)),
      parameters_(options_.defaults),
      motor_(loop_of(options_.kind), options_.time_constant, options_.initial_position) {}

// --- power, NMT --------------------------------------------------------------------------------

void VirtualCia402Drive::power_on(TimeNs now) {
  if (nmt_ != VirtualNmtState::kOff) return;
  last_update_ = now;
  reset_application();
  nmt_ = VirtualNmtState::kInitialising;
  boot_at_ = now + options_.boot_time;
  update_statusword();
}

void VirtualCia402Drive::power_off(TimeNs now) {
  advance(now);
  nmt_ = VirtualNmtState::kOff;
  machine_.reset();
  consumer_armed_ = false;
  update_statusword();
}

void VirtualCia402Drive::reset_application() {
  parameters_ = options_.defaults;
  machine_.reset();
  setpoint_ = 0;
  setpoint_acknowledged_ = false;
  limited_ = false;
  error_code_ = 0;
  error_register_ = 0;
  comm_error_active_ = false;
  reset_communication();
}

void VirtualCia402Drive::reset_communication() {
  parameters_.producer_heartbeat_ms = options_.defaults.producer_heartbeat_ms;
  parameters_.consumer_heartbeat = options_.defaults.consumer_heartbeat;
  parameters_.error_behaviour = options_.defaults.error_behaviour;
  parameters_.tpdo1_transmission_type = options_.defaults.tpdo1_transmission_type;
  parameters_.tpdo1_event_timer_ms = options_.defaults.tpdo1_event_timer_ms;
  consumer_armed_ = false;
  consumer_lost_ = false;
  consumer_lost_at_.reset();
}

void VirtualCia402Drive::boot(TimeNs now) {
  nmt_ = VirtualNmtState::kPreOperational;
  send_heartbeat(NmtState::kBootUp);  // the boot-up message
  next_heartbeat_ = now + parameters_.producer_heartbeat_ms * kNsPerMs;
  machine_.initialised();
  update_statusword();
  if (fault_persists_ && error_code_ == 0) raise_fault(kEmcyGeneric, kErrorRegisterGeneric);
}

void VirtualCia402Drive::enter(VirtualNmtState state, TimeNs now) {
  if (state == nmt_) return;
  nmt_ = state;
  if (state == VirtualNmtState::kOperational) {
    // Event-driven TPDOs go out on entering operational, so the master sees the state at once.
    tpdo_due_ = true;
    next_tpdo_ = now + parameters_.tpdo1_event_timer_ms * kNsPerMs;
  }
}

void VirtualCia402Drive::handle_nmt(const can::CanFrame& frame, TimeNs now) {
  auto message = decode_nmt(frame);
  if (!message) {
    ++counters_.malformed;
    return;
  }
  if (!addresses(*message, options_.node)) return;
  switch (message->command) {
    case NmtCommand::kStart:
      enter(VirtualNmtState::kOperational, now);
      break;
    case NmtCommand::kStop:
      if (nmt_ != VirtualNmtState::kStopped) {
        nmt_ = VirtualNmtState::kStopped;
        // Entering stopped ends the master's connection (0x6007).
        if (power_stage_on()) abort_connection(now);
      }
      break;
    case NmtCommand::kEnterPreOperational:
      enter(VirtualNmtState::kPreOperational, now);
      break;
    case NmtCommand::kResetNode:
      reset_application();
      nmt_ = VirtualNmtState::kInitialising;
      boot_at_ = now + options_.boot_time;
      break;
    case NmtCommand::kResetCommunication:
      if (power_stage_on()) abort_connection(now);
      reset_communication();
      nmt_ = VirtualNmtState::kInitialising;
      boot_at_ = now + options_.boot_time;
      break;
  }
  update_statusword();
}

// --- frames and time ---------------------------------------------------------------------------

void VirtualCia402Drive::on_frame(const can::CanFrame& frame, TimeNs now) {
  if (nmt_ == VirtualNmtState::kOff) return;
  advance(now);
  if (nmt_ == VirtualNmtState::kInitialising) return;  // deaf until the boot-up message
  auto cob = classify(frame);
  if (!cob) return;  // not CANopen of this subset: somebody else's traffic
  switch (cob->service) {
    case Service::kNmt:
      handle_nmt(frame, now);
      break;
    case Service::kSdoRequest:
      if (cob->node == options_.node) handle_sdo(frame, now);
      break;
    case Service::kRpdo1:
      if (cob->node == options_.node) handle_rpdo(frame, now);
      break;
    case Service::kHeartbeat:
      handle_heartbeat(frame, now);
      break;
    default:
      break;
  }
  flush_tpdo(now);
}

void VirtualCia402Drive::on_event(const can::BusEvent& event, TimeNs now) {
  if (nmt_ == VirtualNmtState::kOff) return;
  advance(now);
  if (event.state == can::BusState::kBusOff && !bus_off_) {
    // Bus-off ends the master's connection like a lost heartbeat (0x6007, 0x1029).
    bus_off_ = true;
    communication_error(now, false);
  } else if (bus_off_ && (event.kind == can::EventKind::kRestarted ||
                          event.kind == can::EventKind::kErrorActive ||
                          event.kind == can::EventKind::kInterfaceUp)) {
    bus_off_ = false;
    send_emcy(kEmcyBusOffRecovered,
              static_cast<std::uint8_t>(error_register_ | kErrorRegisterCommunication));
  }
}

void VirtualCia402Drive::update(TimeNs now) {
  can::FrameBatch out;
  update(now, out);
  send_batch(out);
}

void VirtualCia402Drive::update(TimeNs now, can::FrameBatch& out) {
  outbox_ = &out;
  run_timers(now);
  outbox_ = nullptr;
}

void VirtualCia402Drive::run_timers(TimeNs now) {
  advance(now);
  if (nmt_ == VirtualNmtState::kOff || nmt_ == VirtualNmtState::kInitialising) return;

  // Heartbeat consumer: the master's heartbeat, armed by its first reception.
  const std::uint32_t consumer = parameters_.consumer_heartbeat;
  const TimeNs consumer_time = static_cast<TimeNs>(consumer & 0xFFFF) * kNsPerMs;
  if (consumer_armed_ && consumer_time > 0 && now - consumer_last_ > consumer_time) {
    consumer_armed_ = false;
    consumer_lost_ = true;
    consumer_lost_at_ = now;
    ++counters_.heartbeat_events;
    communication_error(now, true);
  }

  // Heartbeat producer.
  const TimeNs period = parameters_.producer_heartbeat_ms * kNsPerMs;
  if (period > 0 && now >= next_heartbeat_) {
    switch (nmt_) {
      case VirtualNmtState::kPreOperational:
        send_heartbeat(NmtState::kPreOperational);
        break;
      case VirtualNmtState::kOperational:
        send_heartbeat(NmtState::kOperational);
        break;
      case VirtualNmtState::kStopped:
        send_heartbeat(NmtState::kStopped);
        break;
      default:
        break;
    }
    next_heartbeat_ += period;
    if (next_heartbeat_ <= now) next_heartbeat_ = now + period;
  }

  // TPDO1 event timer.
  const TimeNs timer = parameters_.tpdo1_event_timer_ms * kNsPerMs;
  if (nmt_ == VirtualNmtState::kOperational && timer > 0 && now >= next_tpdo_) tpdo_due_ = true;
  flush_tpdo(now);
}

void VirtualCia402Drive::advance(TimeNs now) {
  if (now <= last_update_) return;
  if (nmt_ == VirtualNmtState::kInitialising && now >= boot_at_) {
    // Integrate up to the boot instant first, then boot there.
    integrate(boot_at_);
    boot(boot_at_);
  }
  integrate(now);
}

void VirtualCia402Drive::integrate(TimeNs until) {
  while (last_update_ < until) {
    const TimeNs step = std::min(options_.step, until - last_update_);
    step_motor(to_seconds(step));
    last_update_ += step;
    update_statusword();
  }
}

// --- the drive ---------------------------------------------------------------------------------

QuickStopOption VirtualCia402Drive::quick_stop_option() const {
  return static_cast<QuickStopOption>(parameters_.quick_stop_option);
}

bool VirtualCia402Drive::power_stage_on() const {
  switch (machine_.state()) {
    case DriveState::kSwitchedOn:
    case DriveState::kOperationEnabled:
    case DriveState::kQuickStopActive:
    case DriveState::kFaultReactionActive:
      return true;
    default:
      return false;
  }
}

bool VirtualCia402Drive::in_mode() const {
  return parameters_.mode_of_operation == mode_of_operation(options_.kind);
}

double VirtualCia402Drive::clamp_target(double target, bool& limited) const {
  double low = 0.0;
  double high = 0.0;
  if (options_.kind == DriveKind::kTraction) {
    high = parameters_.max_profile_velocity;
    low = -high;
  } else {
    if (parameters_.position_limit_min == 0 && parameters_.position_limit_max == 0) {
      limited = false;
      return target;
    }
    low = parameters_.position_limit_min;
    high = parameters_.position_limit_max;
  }
  limited = target < low || target > high;
  return std::clamp(target, low, high);
}

void VirtualCia402Drive::step_motor(double dt) {
  const auto& p = parameters_;
  const DriveState state = machine_.state();
  const bool halted = (machine_.controlword() & controlword::kHalt) != 0;
  if (nmt_ == VirtualNmtState::kOff) {
    motor_.coast(dt);
    return;
  }
  switch (state) {
    case DriveState::kOperationEnabled: {
      if (!in_mode() || halted) {
        motor_.ramp_to_stop(p.profile_deceleration, dt);
        break;
      }
      MotorRamps ramps;
      ramps.acceleration = p.profile_acceleration;
      ramps.deceleration = p.profile_deceleration;
      if (options_.kind == DriveKind::kTraction) {
        ramps.max_velocity = p.max_profile_velocity;
        bool limited = false;
        setpoint_ = static_cast<std::int32_t>(clamp_target(p.target_velocity, limited));
        limited_ = limited;
      } else {
        ramps.max_velocity = std::min(p.profile_velocity, p.max_profile_velocity);
      }
      motor_.track(setpoint_, ramps, dt);
      break;
    }
    case DriveState::kQuickStopActive:
      switch (quick_stop_option()) {
        case QuickStopOption::kDisableDrive:
          motor_.coast(dt);
          break;
        case QuickStopOption::kSlowDownRamp:
        case QuickStopOption::kSlowDownRampStay:
          motor_.ramp_to_stop(p.profile_deceleration, dt);
          break;
        case QuickStopOption::kQuickStopRamp:
        case QuickStopOption::kQuickStopRampStay:
          motor_.ramp_to_stop(p.quick_stop_deceleration, dt);
          break;
      }
      if (motor_.at_rest(options_.velocity_window) ||
          quick_stop_option() == QuickStopOption::kDisableDrive) {
        after_transition(machine_.quick_stop_done(quick_stop_option()));
      }
      break;
    case DriveState::kFaultReactionActive:
      // Fault reaction option 0x605E = 2: stop on the quick stop ramp, then power off.
      motor_.ramp_to_stop(p.quick_stop_deceleration, dt);
      if (motor_.at_rest(options_.velocity_window)) {
        after_transition(machine_.fault_reaction_done());
      }
      break;
    case DriveState::kSwitchedOn:
      // Power on, no motion: the motor is held.
      motor_.ramp_to_stop(p.quick_stop_deceleration, dt);
      break;
    default:
      motor_.coast(dt);
      break;
  }
}

void VirtualCia402Drive::update_statusword() {
  using namespace statusword;
  const DriveState state = machine_.state();
  std::uint16_t sw = statusword_bits(state);
  if (nmt_ != VirtualNmtState::kOff && state != DriveState::kNotReadyToSwitchOn) {
    sw |= kVoltageEnabled | kRemote;
  }
  if (state == DriveState::kOperationEnabled || state == DriveState::kQuickStopActive) {
    const bool halted = (machine_.controlword() & controlword::kHalt) != 0;
    if (options_.kind == DriveKind::kTraction) {
      const double goal = halted || state == DriveState::kQuickStopActive ? 0.0 : setpoint_;
      if (std::abs(motor_.velocity() - goal) <= options_.velocity_window) sw |= kTargetReached;
      if (std::abs(motor_.velocity()) <= options_.velocity_window) sw |= kSpeedZero;
    } else {
      const bool arrived = motor_.demand_velocity() == 0.0 &&
                           std::abs(motor_.position() - setpoint_) <= options_.position_window;
      if (arrived || ((halted || state == DriveState::kQuickStopActive) &&
                      motor_.at_rest(options_.velocity_window))) {
        sw |= kTargetReached;
      }
      if (setpoint_acknowledged_) sw |= kSetPointAcknowledge;
    }
    if (limited_) sw |= kInternalLimitActive;
  }
  statusword_ = sw;
  if (nmt_ == VirtualNmtState::kOperational && sw != last_tpdo_statusword_) tpdo_due_ = true;
}

void VirtualCia402Drive::apply_controlword(std::uint16_t cw) {
  const std::uint16_t previous = machine_.controlword();
  const DriveTransition transition = machine_.on_controlword(cw, quick_stop_option());
  after_transition(transition);
  if (options_.kind == DriveKind::kSteering) {
    // Profile position set-point handshake: take the target on the rising edge of bit 4 and
    // acknowledge with bit 12; clear the acknowledge when bit 4 falls. Bit 5 (change set
    // immediately) is assumed: every set-point replaces the running one at once.
    const bool new_set_point = (cw & controlword::kNewSetPoint) != 0;
    const bool rising = new_set_point && (previous & controlword::kNewSetPoint) == 0;
    if (rising && machine_.state() == DriveState::kOperationEnabled && in_mode()) {
      bool limited = false;
      double target = parameters_.target_position;
      if ((cw & controlword::kRelative) != 0) target += setpoint_;
      setpoint_ = static_cast<std::int32_t>(clamp_target(target, limited));
      limited_ = limited;
      setpoint_acknowledged_ = true;
    }
    if (!new_set_point) setpoint_acknowledged_ = false;
  }
  update_statusword();
}

void VirtualCia402Drive::after_transition(const DriveTransition& transition) {
  if (transition.number == 0) return;
  switch (transition.next) {
    case DriveState::kOperationEnabled:
      if (options_.kind == DriveKind::kSteering) {
        // Enabled in profile position mode, the drive holds where it is until a set-point.
        setpoint_ = static_cast<std::int32_t>(std::lround(motor_.position()));
        setpoint_acknowledged_ = false;
      }
      break;
    case DriveState::kSwitchOnDisabled:
      if (transition.number == 15) {
        if (fault_persists_) {
          // The cause is still there: straight back into fault.
          raise_fault(error_code_ != 0 ? error_code_ : kEmcyGeneric,
                      error_register_ != 0 ? error_register_ : kErrorRegisterGeneric);
          return;
        }
        error_code_ = 0;
        error_register_ = comm_error_active_ ? kErrorRegisterCommunication : 0;
        send_emcy(kEmcyNoError, error_register_);
      }
      break;
    default:
      break;
  }
  limited_ = false;
  update_statusword();
}

void VirtualCia402Drive::raise_fault(std::uint16_t code, std::uint8_t error_register) {
  error_code_ = code;
  error_register_ = static_cast<std::uint8_t>(error_register | kErrorRegisterGeneric);
  const DriveTransition transition = machine_.fault();
  send_emcy(code, error_register_);
  after_transition(transition);
  update_statusword();
}

void VirtualCia402Drive::inject_fault(std::uint16_t error_code, TimeNs now, bool persistent) {
  if (nmt_ == VirtualNmtState::kOff) return;
  advance(now);
  fault_persists_ = persistent;
  raise_fault(error_code, error_register_for(error_code));
  flush_tpdo(now);
}

void VirtualCia402Drive::abort_connection(TimeNs /*now*/) {
  switch (parameters_.abort_connection_option) {
    case 1:
      raise_fault(kEmcyHeartbeat, kErrorRegisterCommunication);
      break;
    case 2:
      after_transition(machine_.apply(DriveCommand::kDisableVoltage, quick_stop_option()));
      break;
    case 3:
      after_transition(machine_.apply(DriveCommand::kQuickStop, quick_stop_option()));
      break;
    default:
      break;
  }
}

void VirtualCia402Drive::communication_error(TimeNs now, bool heartbeat) {
  const bool faults = parameters_.abort_connection_option == 1 && power_stage_on();
  if (power_stage_on()) abort_connection(now);
  if (!faults) {
    // Without a fault the error is reported as a communication error, reset when the
    // connection is back.
    comm_error_active_ = true;
    error_register_ = static_cast<std::uint8_t>(error_register_ | kErrorRegisterGeneric |
                                                kErrorRegisterCommunication);
    if (heartbeat) send_emcy(kEmcyHeartbeat, error_register_);
  }
  // Communication error behaviour 0x1029:01, only while operational.
  if (nmt_ == VirtualNmtState::kOperational) {
    if (parameters_.error_behaviour == 0) enter(VirtualNmtState::kPreOperational, now);
    if (parameters_.error_behaviour == 2) nmt_ = VirtualNmtState::kStopped;
  }
  update_statusword();
}

void VirtualCia402Drive::handle_heartbeat(const can::CanFrame& frame, TimeNs now) {
  auto heartbeat = decode_heartbeat(frame);
  if (!heartbeat) return;  // a heartbeat is not ours to refuse unless we consume it
  const std::uint32_t consumer = parameters_.consumer_heartbeat;
  const auto producer = static_cast<NodeId>((consumer >> 16) & 0xFF);
  if ((consumer & 0xFFFF) == 0 || producer == 0 || heartbeat->node != producer) return;
  consumer_armed_ = true;
  consumer_last_ = now;
  if (consumer_lost_) {
    consumer_lost_ = false;
    if (comm_error_active_ && !bus_off_) {
      comm_error_active_ = false;
      error_register_ = static_cast<std::uint8_t>(error_register_ & ~kErrorRegisterCommunication);
      if (error_code_ == 0) error_register_ = 0;
      send_emcy(kEmcyNoError, error_register_);
    }
  }
}

void VirtualCia402Drive::handle_rpdo(const can::CanFrame& frame, TimeNs /*now*/) {
  if (nmt_ != VirtualNmtState::kOperational) return;
  auto pdo = decode_rpdo1(frame);
  if (!pdo) {
    ++counters_.malformed;
    return;
  }
  ++counters_.rpdo;
  // The PDO's objects are written first, then the controlword acts on them.
  if (options_.kind == DriveKind::kTraction) {
    parameters_.target_velocity = pdo->target;
  } else {
    parameters_.target_position = pdo->target;
  }
  apply_controlword(pdo->controlword);
}

// --- sending -----------------------------------------------------------------------------------

void VirtualCia402Drive::send(const Result<can::CanFrame>& frame) {
  if (!frame || bus_off_) {
    ++counters_.send_errors;
    return;
  }
  if (outbox_ == nullptr) {
    if (!bus_.send(*frame)) ++counters_.send_errors;
    return;
  }
  if (outbox_->full()) send_batch(*outbox_);
  outbox_->push_back(*frame);
}

void VirtualCia402Drive::send_batch(can::FrameBatch& frames) {
  if (frames.empty()) return;
  if (!bus_.send_batch(frames.frames())) counters_.send_errors += frames.size();
  frames.clear();
}

void VirtualCia402Drive::send_emcy(std::uint16_t code, std::uint8_t error_register) {
  if (nmt_ != VirtualNmtState::kPreOperational && nmt_ != VirtualNmtState::kOperational) return;
  Emergency emergency;
  emergency.node = options_.node;
  emergency.error_code = code;
  emergency.error_register = error_register;
  send(encode(emergency));
  ++counters_.emcy;
}

void VirtualCia402Drive::send_heartbeat(NmtState state) {
  Heartbeat heartbeat;
  heartbeat.node = options_.node;
  heartbeat.state = state;
  send(encode(heartbeat));
  ++counters_.heartbeats;
}

void VirtualCia402Drive::flush_tpdo(TimeNs now) {
  if (!tpdo_due_ || nmt_ != VirtualNmtState::kOperational) {
    tpdo_due_ = false;
    return;
  }
  tpdo_due_ = false;
  Tpdo1 pdo;
  pdo.node = options_.node;
  pdo.statusword = statusword_;
  const double actual =
      options_.kind == DriveKind::kTraction ? motor_.velocity() : motor_.position();
  pdo.actual = static_cast<std::int32_t>(std::lround(actual));
  send(encode(pdo));
  ++counters_.tpdo;
  last_tpdo_statusword_ = statusword_;
  next_tpdo_ = now + parameters_.tpdo1_event_timer_ms * kNsPerMs;
}

}  // namespace react::canopen
