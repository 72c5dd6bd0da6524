#include "react/canopen/driver.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "drive_link.hpp"
#include "react/canopen/sdo.hpp"

namespace react::canopen {
namespace {

constexpr TimeNs kNsPerMs = 1'000'000;

std::string ms_text(TimeNs ns) { return std::to_string(ns / kNsPerMs) + " ms"; }

const Cia402DriverOptions& checked(const Cia402DriverOptions& options) {
  if (auto ok = validate(options); !ok) throw std::invalid_argument(ok.error().message);
  return options;
}

bool faulted(DriveState state) {
  return state == DriveState::kFault || state == DriveState::kFaultReactionActive;
}

}  // namespace

std::string_view to_string(DriverPhase phase) {
  switch (phase) {
    case DriverPhase::kIdle:
      return "idle";
    case DriverPhase::kResetting:
      return "resetting";
    case DriverPhase::kConfiguring:
      return "configuring";
    case DriverPhase::kStarting:
      return "starting";
    case DriverPhase::kRunning:
      return "running";
    case DriverPhase::kRetryWait:
      return "waiting to retry";
  }
  return "unknown";
}

std::string describe_faults(std::uint32_t faults) {
  using namespace driver_fault;
  static constexpr std::pair<std::uint32_t, const char*> kNames[] = {
      {kDriveFault, "drive fault"},
      {kEmergency, "emergency"},
      {kHeartbeatLost, "heartbeat lost"},
      {kBusOff, "bus off"},
      {kBusError, "bus error"},
      {kControlStalled, "control loop stalled"},
      {kBringUpFailed, "bring-up failed"},
      {kSendFailed, "send failed"},
      {kDriveDisabled, "drive disabled"},
      {kDriveReset, "drive reset"},
  };
  std::string text;
  for (const auto& [bit, name] : kNames) {
    if ((faults & bit) == 0) continue;
    if (!text.empty()) text += ", ";
    text += name;
  }
  return text;
}

Result<bool> validate(const Cia402DriverOptions& o) {
  const auto fail = [](const std::string& message) {
    return Result<bool>(react::Error{"CiA 402 driver options: " + message});
  };
  const auto positive = [](double value) { return std::isfinite(value) && value > 0.0; };
  if (!valid_node_id(o.traction_node)) return fail("traction_node must be 1..127");
  if (!valid_node_id(o.steering_node)) return fail("steering_node must be 1..127");
  if (!valid_node_id(o.master_node)) return fail("master_node must be 1..127");
  if (o.traction_node == o.steering_node) {
    return fail("traction_node and steering_node must differ");
  }
  if (o.master_node == o.traction_node || o.master_node == o.steering_node) {
    return fail("master_node must differ from the drives' node ids");
  }
  if (auto ok = validate(o.traction); !ok) return fail(ok.error().message);
  if (auto ok = validate(o.steering); !ok) return fail(ok.error().message);
  if (!positive(o.max_speed)) return fail("max_speed must be > 0");
  if (!positive(o.max_acceleration)) return fail("max_acceleration must be > 0");
  if (!positive(o.quick_stop_deceleration)) return fail("quick_stop_deceleration must be > 0");
  if (!positive(o.max_steering_angle) || o.max_steering_angle >= std::numbers::pi / 2) {
    return fail("max_steering_angle must be in (0, pi/2)");
  }
  if (!positive(o.max_steering_rate)) return fail("max_steering_rate must be > 0");
  if (!positive(o.max_steering_acceleration)) {
    return fail("max_steering_acceleration must be > 0");
  }
  if (o.abort_connection_option < 1 || o.abort_connection_option > 3) {
    return fail("abort_connection_option must be 1, 2 or 3");
  }
  const auto whole_ms = [](TimeNs t) {
    return t > 0 && t % kNsPerMs == 0 && t <= 65535 * kNsPerMs;
  };
  if (!whole_ms(o.heartbeat_period)) {
    return fail("heartbeat_period must be a whole number of ms in 1..65535 ms");
  }
  if (!whole_ms(o.heartbeat_timeout)) {
    return fail("heartbeat_timeout must be a whole number of ms in 1..65535 ms");
  }
  if (o.heartbeat_timeout <= o.heartbeat_period) {
    return fail("heartbeat_timeout must be > heartbeat_period");
  }
  if (!whole_ms(o.pdo_period)) return fail("pdo_period must be a whole number of ms in 1..65535");
  if (o.sdo_timeout <= 0) return fail("sdo_timeout must be > 0");
  if (o.sdo_retries < 0) return fail("sdo_retries must be >= 0");
  if (o.bringup_timeout <= 0) return fail("bringup_timeout must be > 0");
  if (o.command_timeout <= 0) return fail("command_timeout must be > 0");
  if (o.retry_delay < 0) return fail("retry_delay must be >= 0");
  if (o.fault_reset_timeout <= 0) return fail("fault_reset_timeout must be > 0");
  return true;
}

std::vector<can::CanFilter> driver_filters(const Cia402DriverOptions& options) {
  std::vector<can::CanFilter> filters;
  for (const NodeId node : {options.traction_node, options.steering_node}) {
    for (const Service service :
         {Service::kHeartbeat, Service::kSdoResponse, Service::kTpdo1, Service::kEmcy}) {
      filters.push_back(can::CanFilter::exact(cob_id(service, node)));
    }
  }
  return filters;
}

Cia402Driver::Cia402Driver(can::CanBus& bus, Cia402DriverOptions options)
    : bus_(bus), options_(checked(options)) {
  const auto sender = [this](const Result<can::CanFrame>& frame) { send(frame); };
  traction_ =
      std::make_unique<DriveLink>(DriveKind::kTraction, options_.traction_node, options_, sender);
  steering_ =
      std::make_unique<DriveLink>(DriveKind::kSteering, options_.steering_node, options_, sender);
  refresh_status();
}

Cia402Driver::~Cia402Driver() = default;

// --- the caller's commands ---------------------------------------------------------------------

void Cia402Driver::start(TimeNs now) {
  goal_ = DriveGoal::kOperationEnabled;
  commanded_ = false;
  last_command_ = now;
  event_faults_ &= ~driver_fault::kControlStalled;
  // Our heartbeat first: the drives may already be watching for it from an earlier session.
  Heartbeat heartbeat;
  heartbeat.node = options_.master_node;
  heartbeat.state = NmtState::kOperational;
  send(encode(heartbeat));
  next_heartbeat_ = now + options_.heartbeat_period;
  begin_bringup(now);
  refresh_status();
}

void Cia402Driver::stop(TimeNs /*now*/) {
  if (status_.phase == DriverPhase::kRunning) {
    for (DriveLink* link : {traction_.get(), steering_.get()}) {
      send(encode(link->make_shutdown_rpdo()));
    }
  }
  if (status_.phase != DriverPhase::kIdle) send_nmt(NmtCommand::kStop);
  for (DriveLink* link : {traction_.get(), steering_.get()}) link->begin_session();
  goal_ = DriveGoal::kDisabled;
  status_.phase = DriverPhase::kIdle;
  refresh_status();
}

void Cia402Driver::command(double speed_mps, double steering_rad, TimeNs now) {
  if (!std::isfinite(speed_mps) || !std::isfinite(steering_rad)) {
    status_.last_error = "command refused: speed " + std::to_string(speed_mps) + " m/s, steering " +
                         std::to_string(steering_rad) + " rad (not finite)";
    return;
  }
  speed_command_ = std::clamp(speed_mps, -options_.max_speed, options_.max_speed);
  steering_command_ =
      std::clamp(steering_rad, -options_.max_steering_angle, options_.max_steering_angle);
  last_command_ = now;
  commanded_ = true;
  // Out with the next update(), not up to a pdo_period later: the RPDO cycle restarts here.
  if (status_.phase == DriverPhase::kRunning) next_pdo_ = std::min(next_pdo_, now);
}

void Cia402Driver::quick_stop(TimeNs /*now*/) {
  goal_ = DriveGoal::kQuickStop;
  refresh_status();
}

void Cia402Driver::enable(TimeNs now) {
  if (status_.phase != DriverPhase::kIdle) goal_ = DriveGoal::kOperationEnabled;
  enable_deadline_ = now + options_.bringup_timeout;
  event_faults_ &= ~driver_fault::kControlStalled;
  last_command_ = now;
  commanded_ = false;  // the steering holds its position until the next command
  refresh_status();
}

void Cia402Driver::fault_reset(TimeNs now) {
  for (DriveLink* link : {traction_.get(), steering_.get()}) {
    link->request_fault_reset(now, options_.fault_reset_timeout);
  }
  status_.latched_faults = 0;
  enable(now);
}

// --- bring-up ----------------------------------------------------------------------------------

void Cia402Driver::send_nmt(NmtCommand command) {
  // Addressed to each drive, not broadcast: the bus may carry other nodes.
  for (const NodeId node : {options_.traction_node, options_.steering_node}) {
    NmtMessage message;
    message.command = command;
    message.node = node;
    send(encode(message));
  }
}

void Cia402Driver::begin_bringup(TimeNs now) {
  for (DriveLink* link : {traction_.get(), steering_.get()}) link->begin_session();
  status_.phase = DriverPhase::kResetting;
  phase_deadline_ = now + options_.bringup_timeout;
  send_nmt(NmtCommand::kResetNode);
}

void Cia402Driver::fail_bringup(const std::string& why, TimeNs now) {
  event_faults_ |= driver_fault::kBringUpFailed;
  raise(driver_fault::kBringUpFailed, "bring-up failed: " + why);
  bringup_error_ = status_.last_error;
  for (DriveLink* link : {traction_.get(), steering_.get()}) link->begin_session();
  status_.phase = DriverPhase::kRetryWait;
  phase_deadline_ = now + options_.retry_delay;
}

void Cia402Driver::step_phase(TimeNs now) {
  DriveLink& t = *traction_;
  DriveLink& s = *steering_;
  switch (status_.phase) {
    case DriverPhase::kIdle:
      return;
    case DriverPhase::kResetting:
      if (t.booted() && s.booted()) {
        status_.phase = DriverPhase::kConfiguring;
        phase_deadline_ = now + options_.bringup_timeout;
        t.start_configuration(now);
        s.start_configuration(now);
      } else if (now > phase_deadline_) {
        fail_bringup(std::string(t.booted() ? "" : t.name() + " ") +
                         (s.booted() ? "" : s.name() + " ") + "sent no boot-up message within " +
                         ms_text(options_.bringup_timeout) + " of NMT reset node",
                     now);
      }
      return;
    case DriverPhase::kConfiguring:
      t.configure(now);
      s.configure(now);
      for (DriveLink* link : {&t, &s}) {
        if (link->configuration_error()) {
          fail_bringup("configuration: " + *link->configuration_error(), now);
          return;
        }
      }
      // No deadline of its own: every SDO transfer has one.
      if (t.configured() && s.configured()) {
        send_nmt(NmtCommand::kStart);
        for (DriveLink* link : {&t, &s}) {
          link->expect_operational();
          link->watch_heartbeat(now);
        }
        status_.phase = DriverPhase::kStarting;
        phase_deadline_ = now + options_.bringup_timeout;
      }
      return;
    case DriverPhase::kStarting:
      check_heartbeats(now);
      for (DriveLink* link : {&t, &s}) {
        if (link->status().heartbeat_lost) {
          fail_bringup(link->name() + ": heartbeat lost after NMT start", now);
          return;
        }
      }
      if (t.status().nmt == NmtState::kOperational && s.status().nmt == NmtState::kOperational) {
        status_.phase = DriverPhase::kRunning;
        ++status_.bringups;
        event_faults_ &= ~driver_fault::kBringUpFailed;
        running_since_ = now;
        enable_deadline_ = now + options_.bringup_timeout;
        next_pdo_ = now;
      } else if (now > phase_deadline_) {
        fail_bringup("the drives did not report operational within " +
                         ms_text(options_.bringup_timeout) + " of NMT start",
                     now);
      }
      return;
    case DriverPhase::kRunning:
      check_heartbeats(now);
      check_stall(now);
      check_enabled(now);
      for (DriveLink* link : {&t, &s}) {
        if (link->fault_reset_failed(now)) {
          raise(driver_fault::kDriveFault, link->name() + ": fault reset failed: still in " +
                                               std::string(to_string(link->status().state)) +
                                               " after " + ms_text(options_.fault_reset_timeout));
        }
      }
      if (now >= next_pdo_) {
        send_pdos(now);
        next_pdo_ += options_.pdo_period;
        if (next_pdo_ <= now) next_pdo_ = now + options_.pdo_period;
      }
      return;
    case DriverPhase::kRetryWait:
      if (now >= phase_deadline_) begin_bringup(now);
      return;
  }
}

// --- running -----------------------------------------------------------------------------------

void Cia402Driver::check_heartbeats(TimeNs now) {
  for (DriveLink* link : {traction_.get(), steering_.get()}) {
    if (link->check_heartbeat(now, options_.heartbeat_timeout)) {
      raise(driver_fault::kHeartbeatLost, link->name() + ": heartbeat lost (none for " +
                                              ms_text(now - link->status().last_heartbeat) +
                                              ", timeout " + ms_text(options_.heartbeat_timeout) +
                                              ")");
    }
  }
}

void Cia402Driver::check_enabled(TimeNs now) {
  if (goal_ != DriveGoal::kOperationEnabled || enable_deadline_ == 0 || now <= enable_deadline_) {
    return;
  }
  enable_deadline_ = 0;  // once per attempt
  for (const DriveLink* link : {traction_.get(), steering_.get()}) {
    const DriveStatus& drive = link->status();
    if (drive.state == DriveState::kOperationEnabled || faulted(drive.state)) continue;
    raise(driver_fault::kDriveDisabled, link->name() + " did not reach operation enabled within " +
                                            ms_text(options_.bringup_timeout) + " (still " +
                                            std::string(to_string(drive.state)) + ")");
  }
}

void Cia402Driver::check_stall(TimeNs now) {
  if (goal_ != DriveGoal::kOperationEnabled) return;
  const TimeNs since = std::max(last_command_, running_since_);
  if (now - since <= options_.command_timeout) return;
  goal_ = DriveGoal::kQuickStop;
  event_faults_ |= driver_fault::kControlStalled;
  raise(driver_fault::kControlStalled,
        "control loop stalled: no command for " + ms_text(now - since) + " (limit " +
            ms_text(options_.command_timeout) + "); drives quick-stopped");
}

void Cia402Driver::send_pdos(TimeNs /*now*/) {
  const bool hold = !commanded_;
  send(encode(
      traction_->make_rpdo(goal_, traction_counts(options_.traction, speed_command_), hold)));
  send(encode(
      steering_->make_rpdo(goal_, steering_counts(options_.steering, steering_command_), hold)));
}

// --- input -------------------------------------------------------------------------------------

void Cia402Driver::on_frame(const can::CanFrame& frame, TimeNs now) {
  auto cob = classify(frame);
  if (!cob) return;  // not CANopen of this subset: not ours
  DriveLink* link = nullptr;
  if (cob->node == options_.traction_node) link = traction_.get();
  if (cob->node == options_.steering_node) link = steering_.get();
  if (link == nullptr) return;
  const auto malformed = [&](const react::Error& error) {
    ++status_.malformed_frames;
    status_.last_error = link->name() + ": " + error.message;
  };
  switch (cob->service) {
    case Service::kHeartbeat: {
      auto heartbeat = decode_heartbeat(frame);
      if (!heartbeat) return malformed(heartbeat.error());
      link->on_heartbeat(*heartbeat, now);
      const DriverPhase phase = status_.phase;
      if (heartbeat->state == NmtState::kBootUp) {
        if (phase == DriverPhase::kConfiguring || phase == DriverPhase::kStarting ||
            phase == DriverPhase::kRunning) {
          // It lost its configuration: start over.
          raise(driver_fault::kDriveReset, link->name() + " rebooted (boot-up message while " +
                                               std::string(to_string(phase)) +
                                               "); bring-up starts again");
          begin_bringup(now);
        }
      } else if (phase == DriverPhase::kRunning && heartbeat->state != NmtState::kOperational) {
        // It left operational by itself (e.g. its communication error behaviour after losing
        // our heartbeat): back to operational; its 402 state is handled by the controlword.
        status_.last_error = link->name() + " reported " +
                             std::string(to_string(heartbeat->state)) + "; NMT start sent";
        NmtMessage start;
        start.command = NmtCommand::kStart;
        start.node = link->node();
        send(encode(start));
      }
      break;
    }
    case Service::kSdoResponse:
      if (status_.phase == DriverPhase::kConfiguring) {
        link->on_sdo_frame(frame, now);
        if (link->configuration_error())
          fail_bringup("configuration: " + *link->configuration_error(), now);
      }
      break;
    case Service::kTpdo1: {
      auto pdo = decode_tpdo1(frame);
      if (!pdo) return malformed(pdo.error());
      link->on_tpdo(*pdo, now);
      status_.feedback_stamp = now;
      break;
    }
    case Service::kEmcy: {
      auto emergency = decode_emergency(frame);
      if (!emergency) return malformed(emergency.error());
      link->on_emcy(*emergency, now);
      if (emergency->error_code != kEmcyNoError) {
        raise(driver_fault::kEmergency, link->name() + ": " + describe(*emergency));
      }
      break;
    }
    default:
      break;
  }
  refresh_status();
}

void Cia402Driver::on_event(const can::BusEvent& event, TimeNs /*now*/) {
  bus_state_ = event.state;
  switch (event.kind) {
    case can::EventKind::kBusOff:
    case can::EventKind::kInterfaceDown:
      raise(driver_fault::kBusOff, "CAN " + describe(event));
      break;
    case can::EventKind::kErrorPassive:
    case can::EventKind::kTxTimeout:
    case can::EventKind::kNoAck:
    case can::EventKind::kProtocolViolation:
    case can::EventKind::kTransceiverError:
    case can::EventKind::kControllerOverflow:
    case can::EventKind::kBusError:
    case can::EventKind::kFramesDropped:
      raise(driver_fault::kBusError, "CAN " + describe(event));
      break;
    default:
      break;  // warnings, arbitration, recovery: the state says it
  }
  refresh_status();
}

bool Cia402Driver::heartbeat_due(TimeNs now) const {
  if (status_.phase == DriverPhase::kIdle) return false;
  if (now >= next_heartbeat_) return true;
  // Due before the next RPDO cycle: it goes out with this cycle's RPDOs, which saves a
  // transmission and a wake-up of its own.
  const bool pdos_due = status_.phase == DriverPhase::kRunning && now >= next_pdo_;
  return pdos_due && next_heartbeat_ < next_pdo_ + options_.pdo_period;
}

void Cia402Driver::update(TimeNs now) {
  batching_ = true;
  if (heartbeat_due(now)) {
    Heartbeat heartbeat;
    heartbeat.node = options_.master_node;
    heartbeat.state = NmtState::kOperational;
    send(encode(heartbeat));
    if (now < next_heartbeat_) {
      next_heartbeat_ = now + options_.heartbeat_period;  // early: the next one a period on
    } else {
      next_heartbeat_ += options_.heartbeat_period;
      if (next_heartbeat_ <= now) next_heartbeat_ = now + options_.heartbeat_period;
    }
  }
  step_phase(now);
  batching_ = false;
  flush_outbox();
  refresh_status();
}

TimeNs Cia402Driver::next_due(TimeNs now) const {
  switch (status_.phase) {
    case DriverPhase::kIdle:
      return std::numeric_limits<TimeNs>::max();
    case DriverPhase::kRunning:
      return std::min(next_heartbeat_, next_pdo_);
    case DriverPhase::kRetryWait:
      return std::min(next_heartbeat_, phase_deadline_);
    case DriverPhase::kResetting:
    case DriverPhase::kConfiguring:
    case DriverPhase::kStarting:
      break;
  }
  return std::min(next_heartbeat_, now + kBringUpPoll);
}

// --- output and status -------------------------------------------------------------------------

void Cia402Driver::send(const Result<can::CanFrame>& frame) {
  if (!frame) {
    ++status_.send_errors;
    status_.last_error = "cannot encode a frame: " + frame.error().message;
    return;
  }
  if (batching_) {
    if (!outbox_.push_back(*frame)) {
      flush_outbox();
      outbox_.push_back(*frame);
    }
    return;
  }
  account(bus_.send(*frame), 1);
}

void Cia402Driver::flush_outbox() {
  if (outbox_.empty()) return;
  const can::Result<bool> sent = bus_.send_batch(outbox_.frames());
  const std::size_t frames = outbox_.size();
  outbox_.clear();
  account(sent, frames);
}

void Cia402Driver::account(const can::Result<bool>& sent, std::size_t frames) {
  if (sent) {
    send_failing_ = false;
    return;
  }
  status_.send_errors += frames;
  if (!send_failing_) {
    // Once per streak: a bus-off bus fails every send.
    send_failing_ = true;
    raise(driver_fault::kSendFailed, "CAN send failed: " + sent.error().message);
    send_error_ = status_.last_error;
  }
}

void Cia402Driver::raise(std::uint32_t fault, const std::string& why) {
  status_.latched_faults |= fault;
  status_.last_error = why;
}

void Cia402Driver::refresh_status() {
  using namespace driver_fault;
  const DriveLink* links[] = {traction_.get(), steering_.get()};
  std::uint32_t faults = event_faults_;
  if (send_failing_) faults |= kSendFailed;
  if (bus_state_ == can::BusState::kBusOff || bus_state_ == can::BusState::kDown) faults |= kBusOff;
  if (bus_state_ == can::BusState::kErrorPassive) faults |= kBusError;
  const bool running = status_.phase == DriverPhase::kRunning;
  for (const DriveLink* link : links) {
    const DriveStatus& drive = link->status();
    if (drive.feedback_seen && faulted(drive.state)) faults |= kDriveFault;
    if (drive.emcy_active) faults |= kEmergency;
    if (drive.heartbeat_lost) faults |= kHeartbeatLost;
    if (running && goal_ == DriveGoal::kOperationEnabled && link->dropped_out()) {
      faults |= kDriveDisabled;
    }
  }
  status_.faults = faults;
  // Latched: what was raised since the last fault_reset() (a flag still active then counts
  // again only when it clears and comes back).
  status_.latched_faults |= faults & ~previous_faults_;
  previous_faults_ = faults;
  status_.goal = goal_;
  status_.traction = traction_->status();
  status_.steering = steering_->status();
  status_.ready = running && goal_ == DriveGoal::kOperationEnabled &&
                  status_.traction.state == DriveState::kOperationEnabled &&
                  status_.steering.state == DriveState::kOperationEnabled &&
                  !status_.traction.heartbeat_lost && !status_.steering.heartbeat_lost;
  status_.speed = traction_metres(options_.traction, status_.traction.actual);
  status_.steering_angle = steering_radians(options_.steering, status_.steering.actual);

  // The words change only when something they say changes: no allocation per cycle.
  std::uint64_t signature = faults;
  signature = signature * 31 + static_cast<std::uint64_t>(status_.traction.state);
  signature = signature * 31 + static_cast<std::uint64_t>(status_.steering.state);
  signature = signature * 65599 + status_.traction.emcy_code;
  signature = signature * 65599 + status_.steering.emcy_code;
  signature = signature * 31 + status_.traction.error_register;
  signature = signature * 31 + status_.steering.error_register;
  signature = signature * 1000003 + bringup_error_.size() + send_error_.size();
  if (signature == status_signature_) return;
  status_signature_ = signature;

  std::string text;
  const auto add = [&text](const std::string& part) {
    if (!text.empty()) text += "; ";
    text += part;
  };
  for (const DriveLink* link : links) {
    const DriveStatus& drive = link->status();
    if (drive.feedback_seen && faulted(drive.state)) {
      add(link->name() + ": " + std::string(to_string(drive.state)));
    }
    if (drive.emcy_active) {
      Emergency emergency;
      emergency.node = drive.node;
      emergency.error_code = drive.emcy_code;
      emergency.error_register = drive.error_register;
      add(link->name() + ": " + describe(emergency));
    }
    if (drive.heartbeat_lost) add(link->name() + ": heartbeat lost");
    if (running && goal_ == DriveGoal::kOperationEnabled && link->dropped_out()) {
      add(link->name() + ": left operation enabled (" + std::string(to_string(drive.state)) + ")");
    }
  }
  if ((faults & kBusOff) != 0) {
    add(bus_state_ == can::BusState::kDown ? "CAN interface down" : "CAN bus-off");
  }
  if ((faults & kBusError) != 0) add("CAN error passive");
  if ((faults & kControlStalled) != 0) add("control loop stalled: drives quick-stopped");
  if ((faults & kBringUpFailed) != 0) add(bringup_error_);
  if ((faults & kSendFailed) != 0) add(send_error_);
  status_.text = std::move(text);
}

}  // namespace react::canopen
