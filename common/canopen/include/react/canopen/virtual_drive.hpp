#pragma once

#include <cstdint>
#include <optional>
#include <string_view>

#include "react/can/bus.hpp"
#include "react/canopen/cia402.hpp"
#include "react/canopen/motor_model.hpp"
#include "react/canopen/nmt.hpp"
#include "react/canopen/node.hpp"
#include "react/canopen/pdo.hpp"
#include "react/canopen/sdo.hpp"

// The device side of a CiA 402 drive on CANopen, simulated: what the sim_bridge puts on each
// robot's bus in place of the real traction and steering drives, and what the driver's tests
// talk to. It does what a conforming drive does for the subset the driver uses:
//
// - NMT (CiA 301 7.3.2): initialising -> boot-up message -> pre-operational; start, stop,
//   enter pre-operational, reset node (all parameters back to their defaults, the 402 state
//   machine back to not ready) and reset communication (0x1000..0x1FFF only). SDO and EMCY work
//   in pre-operational and operational, PDOs in operational only, nothing but NMT and heartbeat
//   in stopped.
// - The 402 state machine (cia402.hpp) driven by the controlword from RPDO1 or SDO, with the
//   quick stop option code 0x605A, fault reaction (quick stop ramp, then Fault) and fault reset.
// - PDOs with the fixed mapping of pdo.hpp. RPDO1 is applied on reception; TPDO1 is sent when
//   the statusword changes, when the event timer 0x1800:05 expires and on entering operational.
// - An expedited SDO server for the objects the driver uses (objects.hpp); any other object is
//   answered with abort 0x06020000, a missing subindex with 0x06090011, a write of the wrong
//   size with 0x06070010, a write to a read-only entry with 0x06010002, a value out of range
//   with 0x06090030.
// - Heartbeat producer (0x1017) and consumer (0x1016:01, the master's heartbeat). When the
//   master's heartbeat is lost the drive sends EMCY 0x8130, applies the communication error
//   behaviour 0x1029:01 to its NMT state, and, if its power stage is on, the abort connection
//   option code 0x6007 (default 1: fault, i.e. quick stop ramp then Fault). Bus-off is handled
//   the same way.
// - EMCY on every fault and 0x0000 when a fault reset clears it; faults can be injected.
// - The motor (motor_model.hpp) follows the target with a first-order lag.
//
// Time-driven like the driver (node.hpp): no threads, no clock.
namespace react::canopen {

// The drive's NMT state as the simulation sees it (a heartbeat reports the last three).
enum class VirtualNmtState : std::uint8_t {
  kOff,           // not powered: silent
  kInitialising,  // booting; the boot-up message ends it
  kPreOperational,
  kOperational,
  kStopped,
};

std::string_view to_string(VirtualNmtState state);

// The drive's parameters (object dictionary values a reset restores). Units: counts, counts/s,
// counts/s^2, ms.
struct VirtualDriveParameters {
  std::uint16_t producer_heartbeat_ms = 0;         // 0x1017; default 0 (no heartbeat until set)
  std::uint32_t consumer_heartbeat = 0;            // 0x1016:01 (node << 16 | ms); default 0 (off)
  std::uint8_t error_behaviour = 0;                // 0x1029:01; default 0 (pre-operational)
  std::uint8_t tpdo1_transmission_type = 255;      // 0x1800:02; default 255 (event-driven)
  std::uint16_t tpdo1_event_timer_ms = 0;          // 0x1800:05; default 0 (on change only)
  std::int16_t abort_connection_option = 1;        // 0x6007; default 1 (fault)
  std::int16_t quick_stop_option = 2;              // 0x605A; default 2 (quick stop ramp, then off)
  std::int8_t mode_of_operation = 0;               // 0x6060; default 0 (none: no motion)
  std::int32_t target_velocity = 0;                // 0x60FF
  std::int32_t target_position = 0;                // 0x607A
  std::int32_t position_limit_min = 0;             // 0x607D:01; min == max == 0: no limit
  std::int32_t position_limit_max = 0;             // 0x607D:02
  std::uint32_t max_profile_velocity = 1'000'000;  // 0x607F [counts/s]
  std::uint32_t profile_velocity = 100'000;        // 0x6081 [counts/s]
  std::uint32_t profile_acceleration = 1'000'000;  // 0x6083 [counts/s^2]
  std::uint32_t profile_deceleration = 1'000'000;  // 0x6084 [counts/s^2]
  std::uint32_t quick_stop_deceleration = 2'000'000;  // 0x6085 [counts/s^2]

  bool operator==(const VirtualDriveParameters&) const = default;
};

struct VirtualDriveOptions {
  NodeId node = 1;                        // 1..127; default 1
  DriveKind kind = DriveKind::kTraction;  // fixes the PDO mapping and the one supported mode
  double time_constant = 0.01;            // motor lag tau [s], >= 0; default 10 ms (a servo's
                                          //   speed loop with the wheel's inertia)
  TimeNs boot_time = 10'000'000;          // power on / reset to boot-up message; default 10 ms
  TimeNs step = 1'000'000;                // motor integration step, > 0; default 1 ms
  double initial_position = 0.0;          // [counts]; kept over resets (an absolute encoder)
  double velocity_window = 20.0;          // [counts/s] target reached / speed zero; default 20
  double position_window = 20.0;          // [counts] target reached (pp); default 20
  VirtualDriveParameters defaults;        // what power on and reset node start from
};

Result<bool> validate(const VirtualDriveOptions& options);

class VirtualCia402Drive final : public CanNode {
 public:
  // Sends on `bus` (which must outlive the drive). Powered off until power_on(). Precondition:
  // validate(options) (checked: throws std::invalid_argument otherwise).
  VirtualCia402Drive(can::CanBus& bus, VirtualDriveOptions options);

  // Power on: initialising, boot-up message after boot_time.
  void power_on(TimeNs now);
  // Power off: silent at once (a drive that dies or is unplugged), the motor coasts.
  void power_off(TimeNs now);

  void on_frame(const can::CanFrame& frame, TimeNs now) override;
  void on_event(const can::BusEvent& event, TimeNs now) override;
  // Sends what is due (heartbeat, TPDO1) in one send_batch().
  void update(TimeNs now) override;
  // The same, but what it sends is appended to `out`, for the caller to send together with
  // other nodes' frames (a robot's two drives: one send_batch, one UDP datagram, per physics
  // step). A full `out` is sent on the bus and cleared first.
  void update(TimeNs now, can::FrameBatch& out);

  // A fault (over-current, over-temperature, ...) with `error_code` (EMCY code, also in 0x603F):
  // fault reaction, EMCY, then Fault. A `persistent` fault cannot be reset until
  // clear_fault_cause().
  void inject_fault(std::uint16_t error_code, TimeNs now, bool persistent = false);
  void clear_fault_cause() { fault_persists_ = false; }

  // Observers.
  const VirtualDriveOptions& options() const { return options_; }
  NodeId node() const { return options_.node; }
  VirtualNmtState nmt_state() const { return nmt_; }
  DriveState state() const { return machine_.state(); }
  std::uint16_t statusword() const { return statusword_; }
  std::uint16_t controlword() const { return machine_.controlword(); }
  const VirtualDriveParameters& parameters() const { return parameters_; }
  const MotorModel& motor() const { return motor_; }
  double position() const { return motor_.position(); }  // [counts]
  double velocity() const { return motor_.velocity(); }  // [counts/s]
  // The set-point in force: target velocity (pv) or the last accepted target position (pp).
  std::int32_t setpoint() const { return setpoint_; }
  std::uint16_t error_code() const { return error_code_; }         // 0x603F
  std::uint8_t error_register() const { return error_register_; }  // 0x1001
  // Whether the master's heartbeat was configured, seen, and then lost (until it comes back).
  bool master_heartbeat_lost() const { return consumer_lost_; }
  // When the loss was detected, if it was.
  std::optional<TimeNs> master_heartbeat_lost_at() const { return consumer_lost_at_; }

  struct Counters {
    std::uint64_t rpdo = 0;              // RPDO1 applied
    std::uint64_t tpdo = 0;              // TPDO1 sent
    std::uint64_t sdo = 0;               // SDO requests answered
    std::uint64_t sdo_aborts = 0;        // of which with an abort
    std::uint64_t emcy = 0;              // EMCY sent
    std::uint64_t heartbeats = 0;        // heartbeats sent (boot-up included)
    std::uint64_t heartbeat_events = 0;  // master heartbeat losses
    std::uint64_t malformed = 0;         // frames for this node it could not decode
    std::uint64_t send_errors = 0;       // frames its bus did not send (not those of an
                                         //   update(now, out) batch: the caller sends those)
  };
  const Counters& counters() const { return counters_; }

 private:
  // update()'s work: the motor to `now`, the master's heartbeat watched, our heartbeat and
  // TPDO1 when due.
  void run_timers(TimeNs now);
  // Sends `frame` on the bus, or appends it to outbox_ during update(now, out).
  void send(const Result<can::CanFrame>& frame);
  void send_batch(can::FrameBatch& frames);  // and clears it
  void send_emcy(std::uint16_t code, std::uint8_t error_register);
  void send_heartbeat(NmtState state);
  void flush_tpdo(TimeNs now);  // sends TPDO1 if due (operational only)
  void boot(TimeNs now);
  void reset_application();
  void reset_communication();
  void enter(VirtualNmtState state, TimeNs now);
  void advance(TimeNs now);  // boots if due, integrates the motor up to now
  void integrate(TimeNs until);

  void handle_nmt(const can::CanFrame& frame, TimeNs now);
  void handle_sdo(const can::CanFrame& frame, TimeNs now);
  void handle_rpdo(const can::CanFrame& frame, TimeNs now);
  void handle_heartbeat(const can::CanFrame& frame, TimeNs now);

  void apply_controlword(std::uint16_t controlword);
  void after_transition(const DriveTransition& transition);
  void abort_connection(TimeNs now);                     // the 0x6007 reaction
  void communication_error(TimeNs now, bool heartbeat);  // lost heartbeat or bus-off
  void raise_fault(std::uint16_t code, std::uint8_t error_register);
  void step_motor(double dt);
  void update_statusword();
  double clamp_target(double target, bool& limited) const;
  QuickStopOption quick_stop_option() const;
  bool power_stage_on() const;
  bool in_mode() const;

  // SDO server.
  SdoResponse serve(const SdoRequest& request, TimeNs now);
  // 0 and the value in `out`, or the abort code.
  std::uint32_t read_object(ObjectAddress address, SdoData& out) const;
  // 0, or the abort code.
  std::uint32_t write_object(ObjectAddress address, const SdoData& data, bool size_indicated,
                             TimeNs now);

  can::CanBus& bus_;
  VirtualDriveOptions options_;
  VirtualDriveParameters parameters_;
  DeviceStateMachine machine_;
  MotorModel motor_;

  VirtualNmtState nmt_ = VirtualNmtState::kOff;
  TimeNs last_update_ = 0;
  can::FrameBatch* outbox_ = nullptr;  // during update(now, out): &out
  TimeNs boot_at_ = 0;
  TimeNs next_heartbeat_ = 0;
  TimeNs next_tpdo_ = 0;
  bool tpdo_due_ = false;
  std::uint16_t last_tpdo_statusword_ = 0;

  std::uint16_t statusword_ = 0;
  std::int32_t setpoint_ = 0;
  bool setpoint_acknowledged_ = false;  // pp: statusword bit 12
  bool limited_ = false;                // statusword bit 11

  std::uint16_t error_code_ = 0;
  std::uint8_t error_register_ = 0;
  bool fault_persists_ = false;
  bool comm_error_active_ = false;  // EMCY 0x8130/bus-off sent without a fault
  bool bus_off_ = false;

  // Heartbeat consumer: armed by the first heartbeat after configuration.
  bool consumer_armed_ = false;
  TimeNs consumer_last_ = 0;
  bool consumer_lost_ = false;
  std::optional<TimeNs> consumer_lost_at_;

  Counters counters_;
};

}  // namespace react::canopen
