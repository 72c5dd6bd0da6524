#include "drive_link.hpp"

#include <cmath>

#include "react/canopen/objects.hpp"

namespace react::canopen {
namespace {

std::uint16_t ms(TimeNs ns) { return static_cast<std::uint16_t>(ns / 1'000'000); }

bool faulted(DriveState state) {
  return state == DriveState::kFault || state == DriveState::kFaultReactionActive;
}

SdoClientOptions sdo_options(const Cia402DriverOptions& options) {
  SdoClientOptions sdo;
  sdo.timeout = options.sdo_timeout;
  sdo.retries = options.sdo_retries;
  return sdo;
}

}  // namespace

DriveLink::DriveLink(DriveKind kind, NodeId node, const Cia402DriverOptions& options, SendFn send)
    : name_(std::string(to_string(kind)) + " drive (node " + std::to_string(node) + ")"),
      send_(std::move(send)),
      sdo_(node, sdo_options(options)) {
  status_.kind = kind;
  status_.node = node;
  build_script(options);
}

void DriveLink::write(ObjectAddress address, SdoData data, std::string what) {
  ConfigItem item;
  item.request = SdoRequest::download(status_.node, address, data);
  item.what = std::move(what);
  script_.push_back(std::move(item));
}

void DriveLink::check(ObjectAddress address, std::uint8_t size, std::uint32_t expect,
                      std::string what, std::uint32_t mask) {
  ConfigItem item;
  item.request = SdoRequest::upload(status_.node, address);
  item.size = size;
  item.expect = expect;
  item.mask = mask;
  item.what = std::move(what);
  script_.push_back(std::move(item));
}

void DriveLink::build_script(const Cia402DriverOptions& o) {
  const bool traction = status_.kind == DriveKind::kTraction;
  const PdoMapping mapping = pdo_mapping(status_.kind);
  // What the drive is and how its PDOs are laid out, before anything relies on it.
  check(od::kDeviceType, 4, 0x0192, "device type (profile CiA 402 in the low word)", 0xFFFF);
  check(od::kRpdo1Mapping1, 4, mapping.rpdo1[0], "RPDO1 mapping entry 1 (controlword 0x6040)");
  check(od::kRpdo1Mapping2, 4, mapping.rpdo1[1],
        traction ? "RPDO1 mapping entry 2 (target velocity 0x60FF)"
                 : "RPDO1 mapping entry 2 (target position 0x607A)");
  check(od::kTpdo1Mapping1, 4, mapping.tpdo1[0], "TPDO1 mapping entry 1 (statusword 0x6041)");
  check(od::kTpdo1Mapping2, 4, mapping.tpdo1[1],
        traction ? "TPDO1 mapping entry 2 (velocity actual 0x606C)"
                 : "TPDO1 mapping entry 2 (position actual 0x6064)");
  // Mode of operation, read back from the display object: the drive may refuse a mode.
  const std::int8_t mode = mode_of_operation(status_.kind);
  write(od::kModesOfOperation, SdoData::i8(mode), "modes of operation");
  check(od::kModesOfOperationDisplay, 1, static_cast<std::uint8_t>(mode),
        traction ? "modes of operation display (3, profile velocity)"
                 : "modes of operation display (1, profile position)");
  // Profile parameters, in counts.
  if (traction) {
    const TractionScaling& s = o.traction;
    write(od::kMaxProfileVelocity, SdoData::u32(to_counts_u32(traction_counts(s, o.max_speed))),
          "max profile velocity");
    const std::uint32_t acceleration = to_counts_u32(traction_counts(s, o.max_acceleration));
    write(od::kProfileAcceleration, SdoData::u32(acceleration), "profile acceleration");
    write(od::kProfileDeceleration, SdoData::u32(acceleration), "profile deceleration");
    write(od::kQuickStopDeceleration,
          SdoData::u32(to_counts_u32(traction_counts(s, o.quick_stop_deceleration))),
          "quick stop deceleration");
  } else {
    const SteeringScaling& s = o.steering;
    const std::uint32_t rate = to_counts_u32(steering_counts(s, o.max_steering_rate));
    write(od::kMaxProfileVelocity, SdoData::u32(rate), "max profile velocity");
    write(od::kProfileVelocity, SdoData::u32(rate), "profile velocity");
    const std::uint32_t acceleration =
        to_counts_u32(steering_counts(s, o.max_steering_acceleration));
    write(od::kProfileAcceleration, SdoData::u32(acceleration), "profile acceleration");
    write(od::kProfileDeceleration, SdoData::u32(acceleration), "profile deceleration");
    write(od::kQuickStopDeceleration, SdoData::u32(acceleration), "quick stop deceleration");
    const std::int32_t limit = to_counts_i32(steering_counts(s, o.max_steering_angle));
    write(od::kSoftwarePositionLimitMin, SdoData::i32(-limit), "software position limit min");
    write(od::kSoftwarePositionLimitMax, SdoData::i32(limit), "software position limit max");
  }
  write(od::kAbortConnectionOption, SdoData::i16(o.abort_connection_option),
        "abort connection option code");
  // Communication last: once the drive watches our heartbeat, the clock runs.
  write(od::kTpdo1EventTimer, SdoData::u16(ms(o.pdo_period)), "TPDO1 event timer");
  write(od::kProducerHeartbeatTime, SdoData::u16(ms(o.heartbeat_period)),
        "producer heartbeat time");
  write(od::kConsumerHeartbeat1,
        SdoData::u32(static_cast<std::uint32_t>(o.master_node) << 16 | ms(o.heartbeat_timeout)),
        "consumer heartbeat time (our heartbeat)");
}

void DriveLink::begin_session() {
  sdo_.cancel();
  next_item_ = 0;
  configured_ = false;
  configuration_error_.reset();
  booted_ = false;
  watching_ = false;
  status_.heartbeat_seen = false;
  status_.heartbeat_lost = false;
  status_.feedback_seen = false;
  status_.state = DriveState::kNotReadyToSwitchOn;
  status_.statusword = 0;
  previous_controlword_ = 0;
  handshake_.reset();
  was_enabled_ = false;
  reset_pending_ = false;
}

void DriveLink::on_heartbeat(const Heartbeat& heartbeat, TimeNs now) {
  status_.heartbeat_seen = true;
  status_.nmt = heartbeat.state;
  status_.last_heartbeat = now;
  status_.heartbeat_lost = false;
  heard_at_ = now;
  if (heartbeat.state == NmtState::kBootUp) booted_ = true;
}

void DriveLink::on_tpdo(const Tpdo1& pdo, TimeNs now) {
  status_.feedback_seen = true;
  status_.statusword = pdo.statusword;
  status_.state = state_from_statusword(pdo.statusword);
  status_.actual = pdo.actual;
  status_.last_feedback = now;
  if (status_.state == DriveState::kOperationEnabled) was_enabled_ = true;
  if (reset_pending_ && !faulted(status_.state)) reset_pending_ = false;  // it took
}

void DriveLink::on_emcy(const Emergency& emergency, TimeNs /*now*/) {
  ++status_.emcy_count;
  status_.emcy_code = emergency.error_code;
  status_.error_register = emergency.error_register;
  status_.emcy_active = emergency.error_code != kEmcyNoError;
}

void DriveLink::start_configuration(TimeNs now) {
  next_item_ = 0;
  configured_ = false;
  configuration_error_.reset();
  configure(now);
}

void DriveLink::handle(const SdoStep& step) {
  if (step.send) send_(*step.send);
  if (!step.done) return;
  const SdoResult& result = *step.done;
  const ConfigItem& item = script_[next_item_];
  if (!result.ok) {
    configuration_error_ = name_ + ": " + item.what + ": " + result.error;
    return;
  }
  if (item.expect) {
    const std::uint32_t value = result.data.as_unsigned() & item.mask;
    if (value != *item.expect) {
      configuration_error_ = name_ + ": " + item.what + " " + to_string(item.request.address) +
                             " is " + hex(value) + ", expected " + hex(*item.expect);
      return;
    }
  }
  ++next_item_;
}

void DriveLink::on_sdo_frame(const can::CanFrame& frame, TimeNs now) {
  if (configured_ || configuration_error_ || !sdo_.busy()) return;
  handle(sdo_.on_frame(frame, now));
  configure(now);
}

void DriveLink::configure(TimeNs now) {
  if (configured_ || configuration_error_) return;
  if (sdo_.busy()) {
    handle(sdo_.update(now));
    if (sdo_.busy() || configuration_error_) return;
  }
  if (next_item_ >= script_.size()) {
    configured_ = true;
    return;
  }
  const ConfigItem& item = script_[next_item_];
  auto frame = sdo_.start(item.request, item.size, now);
  if (!frame) {
    configuration_error_ = name_ + ": " + frame.error().message;
    return;
  }
  send_(*frame);
}

void DriveLink::watch_heartbeat(TimeNs now) {
  watching_ = true;
  heard_at_ = now;
  status_.heartbeat_lost = false;
}

bool DriveLink::check_heartbeat(TimeNs now, TimeNs timeout) {
  if (!watching_ || status_.heartbeat_lost) return false;
  if (now - heard_at_ <= timeout) return false;
  status_.heartbeat_lost = true;
  return true;
}

Rpdo1 DriveLink::make_rpdo(DriveGoal goal, double target, bool hold) {
  Rpdo1 pdo;
  pdo.node = status_.node;
  const DriveState state = status_.feedback_seen ? status_.state : DriveState::kNotReadyToSwitchOn;
  // One fault reset edge per request: a drive whose fault persists is not reset again and
  // again (each attempt would fault it anew).
  std::uint16_t cw =
      master_controlword(state, goal, reset_pending_ && !reset_edge_sent_, previous_controlword_);
  if ((cw & controlword::kFaultReset) != 0) reset_edge_sent_ = true;
  if (goal != DriveGoal::kOperationEnabled) was_enabled_ = false;  // leaving is what we asked
  const bool moving =
      goal == DriveGoal::kOperationEnabled && state == DriveState::kOperationEnabled;
  if (status_.kind == DriveKind::kTraction) {
    pdo.target = moving ? to_counts_i32(target) : 0;
  } else if (moving && !hold) {
    const SetPointHandshake::Output out =
        handshake_.next(to_counts_i32(target), status_.statusword);
    cw |= out.bits;
    pdo.target = out.target;
  } else {
    // Not moving (or no command yet): hold the position the drive reports.
    handshake_.reset();
    pdo.target = status_.actual;
  }
  pdo.controlword = cw;
  previous_controlword_ = cw;
  return pdo;
}

Rpdo1 DriveLink::make_shutdown_rpdo() {
  Rpdo1 pdo;
  pdo.node = status_.node;
  pdo.controlword = controlword::kCommandShutdown;
  pdo.target = status_.kind == DriveKind::kTraction ? 0 : status_.actual;
  previous_controlword_ = pdo.controlword;
  return pdo;
}

void DriveLink::request_fault_reset(TimeNs now, TimeNs timeout) {
  if (!status_.feedback_seen || !faulted(status_.state)) return;
  reset_pending_ = true;
  reset_edge_sent_ = false;
  reset_deadline_ = now + timeout;
  was_enabled_ = false;  // the way back passes switch on disabled
}

bool DriveLink::fault_reset_failed(TimeNs now) {
  if (!reset_pending_ || now < reset_deadline_) return false;
  reset_pending_ = false;
  return true;
}

bool DriveLink::dropped_out() const {
  if (!was_enabled_ || !status_.feedback_seen) return false;
  switch (status_.state) {
    case DriveState::kSwitchOnDisabled:
    case DriveState::kReadyToSwitchOn:
    case DriveState::kSwitchedOn:
    case DriveState::kNotReadyToSwitchOn:
      return true;
    default:
      return false;
  }
}

}  // namespace react::canopen
