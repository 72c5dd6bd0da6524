#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "react/can/bus.hpp"
#include "react/canopen/cia402.hpp"
#include "react/canopen/emcy.hpp"
#include "react/canopen/nmt.hpp"
#include "react/canopen/node.hpp"
#include "react/canopen/pdo.hpp"
#include "react/canopen/scaling.hpp"

// The robot agent's side of its two CiA 402 drives (the CANopen master): traction in profile
// velocity mode, steering in profile position mode, on one CanBus.
//
// Bring-up, retried after retry_delay whenever a step fails:
//   1. NMT reset node to each drive; wait for both boot-up messages.
//   2. SDO configuration of each drive (both at once, one transfer at a time per drive): check
//      the device type 0x1000 (CiA 402) and the PDO mapping 0x1600/0x1A00 (pdo.hpp), write the
//      mode of operation 0x6060 and read it back from 0x6061, the profile parameters (traction:
//      max profile velocity 0x607F, acceleration 0x6083, deceleration 0x6084, quick stop
//      deceleration 0x6085; steering: profile velocity 0x6081, 0x6083, 0x6084, 0x6085 and the
//      software position limits 0x607D), the abort connection option 0x6007, the TPDO1 event
//      timer 0x1800:05, the drive's heartbeat 0x1017 and its consumer of ours 0x1016:01 (our
//      node id, heartbeat_timeout).
//   3. NMT start; wait until both drives' heartbeats say operational.
//   4. Running: an RPDO1 to each drive every pdo_period, and at the next update() after each
//      command() (the cycle restarts there, so a command waits for no cycle), with the controlword
//      that moves it toward operation enabled (cia402.hpp master_controlword) and the commanded
//      wheel speed (m/s -> counts/s) or steering angle (rad -> counts, with the profile position
//      set-point handshake); TPDO1s give the measured speed and steering angle. What one
//      update() sends (the heartbeat and both RPDOs) goes to the bus as one send_batch(): one
//      datagram on the UDP bus instead of three.
// All along: our heartbeat every heartbeat_period from start() on (while running, one that
// falls due before the next RPDO cycle goes out with this cycle's RPDOs: early, never late, and
// spaced by at most the period), and each drive's heartbeat
// watched with heartbeat_timeout once configured. A drive that reboots (boot-up message) has
// lost its configuration: bring-up starts again. A running drive that reports pre-operational
// or stopped (its communication error behaviour after losing our heartbeat) gets NMT start.
//
// Safety. If command() is not called for command_timeout while running, the driver quick-stops
// both drives (controlword 0x02) and holds them there until enable() or fault_reset(). Drive
// faults, EMCYs, a lost heartbeat, bus-off or bus errors are reported in status() (flags and
// words) for the agent to brake and report; the driver itself does not stop the drives for
// them (a faulted drive stops by itself, a drive that lost our heartbeat too). A drive in Fault
// stays there until fault_reset().
//
// Time-driven (node.hpp): the caller hands in frames and events with on_frame()/on_event(), calls
// update(now) often (at least every pdo_period; it sends what is due) and command() from its
// control loop. No threads, no clock, no blocking.
namespace react::canopen {

struct Cia402DriverOptions {
  NodeId traction_node = 1;  // 1..127; default 1
  NodeId steering_node = 2;  // 1..127, != traction_node; default 2
  // Our own node id: we send our heartbeat on 0x700 + master_node and the drives watch it.
  // 1..127, != the drives'; default 127.
  NodeId master_node = 127;

  TractionScaling traction;  // wheel radius, gear ratio, encoder counts per motor radian
  SteeringScaling steering;  // encoder counts per radian of steering angle

  // Limits, in the robot's units. Commands are clamped to them and the drives are configured
  // with them, so a drive enforces them too.
  double max_speed = 1.0;                   // [m/s] > 0: |command| and 0x607F; default 1
  double max_acceleration = 2.0;            // [m/s^2] > 0: 0x6083, 0x6084 (traction); default 2
  double quick_stop_deceleration = 6.0;     // [m/s^2] > 0: 0x6085 (traction); default 6
  double max_steering_angle = 0.5;          // [rad] in (0, pi/2): |command| and 0x607D; def. 0.5
  double max_steering_rate = 3.0;           // [rad/s] > 0: 0x6081; default 3
  double max_steering_acceleration = 30.0;  // [rad/s^2] > 0: 0x6083/4/5 (steering); default 30
  // What a drive does when it loses our heartbeat while its power stage is on (0x6007): 1 fault
  // (default: it stops on its quick stop ramp and waits for a fault reset), 2 disable voltage,
  // 3 quick stop; 0 (nothing) is refused.
  std::int16_t abort_connection_option = 1;

  TimeNs heartbeat_period = 20'000'000;  // [ns] ours, and each drive's (0x1017); default 20 ms
  // [ns] How long a drive waits for our heartbeat (0x1016:01) and we wait for a drive's; >
  // heartbeat_period, whole ms, <= 65535 ms; default 60 ms (with a 6 m/s^2 quick stop, a drive
  // at 0.5 m/s stands still within 200 ms of losing the agent).
  TimeNs heartbeat_timeout = 60'000'000;
  TimeNs pdo_period = 10'000'000;    // [ns] RPDO cycle and TPDO event timer; default 10 ms
  TimeNs sdo_timeout = 100'000'000;  // [ns] per SDO request; default 100 ms
  int sdo_retries = 2;               // SDO requests sent again after a timeout; default 2
  // [ns] each of: boot-up after NMT reset, operational after NMT start (both fail the bring-up),
  // operation enabled after start or enable() (reported); default 2 s. The SDO configuration
  // is bounded by sdo_timeout and sdo_retries.
  TimeNs bringup_timeout = 2'000'000'000;
  TimeNs command_timeout = 100'000'000;      // [ns] control-loop stall -> quick stop; 100 ms
  TimeNs retry_delay = 1'000'000'000;        // [ns] a failed bring-up starts again after; 1 s
  TimeNs fault_reset_timeout = 500'000'000;  // [ns] a drive still in Fault after: failed; 0.5 s
};

// Every rule above; the error names the field.
Result<bool> validate(const Cia402DriverOptions& options);

// Where the driver is in bring-up.
enum class DriverPhase : std::uint8_t {
  kIdle,         // not started, or stopped
  kResetting,    // NMT reset sent; waiting for the boot-up messages
  kConfiguring,  // SDO configuration
  kStarting,     // NMT start sent; waiting for operational heartbeats
  kRunning,      // cyclic PDOs; the drives follow the goal
  kRetryWait,    // a step failed; bring-up starts again after retry_delay
};

std::string_view to_string(DriverPhase phase);

// Fault flags of DriverStatus::faults and ::latched_faults.
namespace driver_fault {
inline constexpr std::uint32_t kDriveFault = 1U << 0;      // a drive is in fault (reaction)
inline constexpr std::uint32_t kEmergency = 1U << 1;       // a drive's EMCY is active
inline constexpr std::uint32_t kHeartbeatLost = 1U << 2;   // a drive's heartbeat timed out
inline constexpr std::uint32_t kBusOff = 1U << 3;          // bus-off, or the interface is down
inline constexpr std::uint32_t kBusError = 1U << 4;        // error passive, or error frames
inline constexpr std::uint32_t kControlStalled = 1U << 5;  // no command(): quick stop latched
inline constexpr std::uint32_t kBringUpFailed = 1U << 6;   // the last bring-up attempt failed
inline constexpr std::uint32_t kSendFailed = 1U << 7;      // CanBus::send failed
inline constexpr std::uint32_t kDriveDisabled = 1U << 8;   // a running drive left operation
                                                           //   enabled without a fault, or did
                                                           //   not reach it in bringup_timeout
inline constexpr std::uint32_t kDriveReset = 1U << 9;      // a drive rebooted by itself
}  // namespace driver_fault

// "drive fault, heartbeat lost", "" for 0.
std::string describe_faults(std::uint32_t faults);

// What the driver knows of one drive.
struct DriveStatus {
  DriveKind kind = DriveKind::kTraction;
  NodeId node = 0;
  bool heartbeat_seen = false;
  NmtState nmt = NmtState::kBootUp;  // from its last heartbeat
  TimeNs last_heartbeat = 0;
  bool heartbeat_lost = false;
  bool feedback_seen = false;    // a TPDO1 arrived since bring-up began
  std::uint16_t statusword = 0;  // from its last TPDO1
  DriveState state = DriveState::kNotReadyToSwitchOn;
  std::int32_t actual = 0;  // velocity actual [counts/s] or position actual [counts]
  TimeNs last_feedback = 0;
  bool emcy_active = false;     // an EMCY with a code != 0 and no 0x0000 since
  std::uint16_t emcy_code = 0;  // the last EMCY's
  std::uint8_t error_register = 0;
  std::uint64_t emcy_count = 0;
};

struct DriverStatus {
  DriverPhase phase = DriverPhase::kIdle;
  DriveGoal goal = DriveGoal::kDisabled;
  // Running, goal operation enabled, both drives in operation enabled and heard from: commands
  // move the robot.
  bool ready = false;
  double speed = 0.0;                // measured wheel speed [m/s] (traction velocity actual)
  double steering_angle = 0.0;       // measured steering angle [rad] (steering position actual)
  TimeNs feedback_stamp = 0;         // the latest TPDO1 of either drive
  std::uint32_t faults = 0;          // driver_fault flags active now
  std::uint32_t latched_faults = 0;  // every flag raised since the last fault_reset()
                                     //   (and events: EMCYs, reboots, send failures)
  std::string text;        // the active faults in words ("" if none), naming drives and codes
  std::string last_error;  // the latest problem in words, kept after it clears
  DriveStatus traction;
  DriveStatus steering;
  std::uint64_t bringups = 0;          // completed bring-ups
  std::uint64_t malformed_frames = 0;  // frames of our drives that failed to decode
  std::uint64_t send_errors = 0;       // frames the bus did not send (or could not be encoded)
};

// The receive filters that pass exactly the frames the driver reads (heartbeat, SDO response,
// TPDO1 and EMCY of both drives), for CanBus::set_filters on a bus shared with other traffic.
std::vector<can::CanFilter> driver_filters(const Cia402DriverOptions& options);

class DriveLink;

class Cia402Driver final : public CanNode {
 public:
  // Sends on `bus`, which must outlive the driver. Precondition: validate(options) (checked:
  // throws std::invalid_argument otherwise). Idle until start().
  Cia402Driver(can::CanBus& bus, Cia402DriverOptions options);
  ~Cia402Driver() override;
  Cia402Driver(const Cia402Driver&) = delete;
  Cia402Driver& operator=(const Cia402Driver&) = delete;

  // Begins bring-up (from any phase); the goal becomes operation enabled.
  void start(TimeNs now);
  // Orderly stop: shutdown controlword to both drives, NMT stop, our heartbeat ends. Idle.
  void stop(TimeNs now);

  // The control loop's command: wheel speed [m/s] and steering angle [rad], clamped to the
  // limits. Also what keeps the stall watchdog quiet. A non-finite value is refused (recorded in
  // last_error) and does not count as a command. Running, it goes out with the next update().
  void command(double speed_mps, double steering_rad, TimeNs now);
  // Quick stop both drives and hold them there (goal quick stop) until enable()/fault_reset().
  void quick_stop(TimeNs now);
  // Goal operation enabled again after a quick stop or a stall (faulted drives stay in fault).
  void enable(TimeNs now);
  // Fault reset for drives in Fault (rising edge of controlword bit 7), then enable(); clears
  // latched_faults.
  void fault_reset(TimeNs now);

  void on_frame(const can::CanFrame& frame, TimeNs now) override;
  void on_event(const can::BusEvent& event, TimeNs now) override;
  void update(TimeNs now) override;

  // When update() is next due, for a loop that sleeps until then or until a frame comes. Running:
  // our next heartbeat or RPDO cycle, which also bounds how late a lost drive heartbeat, a stall
  // or a missed enable is noticed (one pdo_period at most). Bringing the drives up: `now` +
  // kBringUpPoll (SDO exchanges, boot-up and operational waits have their own timeouts). Waiting
  // to retry a bring-up: the retry or our heartbeat. Idle: never (max()).
  TimeNs next_due(TimeNs now) const;
  static constexpr TimeNs kBringUpPoll = 2'000'000;  // [ns]

  const DriverStatus& status() const { return status_; }
  const Cia402DriverOptions& options() const { return options_; }

 private:
  // Sends `frame`, or while update() runs queues it in outbox_ for one send_batch().
  void send(const Result<can::CanFrame>& frame);
  void flush_outbox();
  // A send of `frames` frames: a failure counts them and raises kSendFailed once per streak.
  void account(const can::Result<bool>& sent, std::size_t frames);
  bool heartbeat_due(TimeNs now) const;
  void send_nmt(NmtCommand command);
  void begin_bringup(TimeNs now);
  void fail_bringup(const std::string& why, TimeNs now);
  void step_phase(TimeNs now);
  void check_heartbeats(TimeNs now);
  void check_stall(TimeNs now);
  void check_enabled(TimeNs now);
  void send_pdos(TimeNs now);
  void raise(std::uint32_t fault, const std::string& why);
  void refresh_status();

  can::CanBus& bus_;
  Cia402DriverOptions options_;
  std::unique_ptr<DriveLink> traction_;
  std::unique_ptr<DriveLink> steering_;
  DriverStatus status_;

  DriveGoal goal_ = DriveGoal::kDisabled;
  TimeNs phase_deadline_ = 0;
  TimeNs next_heartbeat_ = 0;
  TimeNs next_pdo_ = 0;
  TimeNs last_command_ = 0;
  TimeNs running_since_ = 0;
  TimeNs enable_deadline_ = 0;  // goal operation enabled since: reached by then, or reported
  bool commanded_ = false;      // a command() since the last enable
  double speed_command_ = 0.0;
  double steering_command_ = 0.0;
  can::BusState bus_state_ = can::BusState::kErrorActive;
  std::uint32_t event_faults_ = 0;
  std::uint32_t previous_faults_ = 0;  // status_.faults at the last refresh  // active flags that
                                       // come from events (stall, bring-up)
  bool send_failing_ = false;
  bool batching_ = false;  // inside update(): send() queues into outbox_
  can::FrameBatch outbox_;
  std::string bringup_error_;  // words for kBringUpFailed
  std::string send_error_;     // words for kSendFailed
  std::uint64_t status_signature_ = 0;
};

}  // namespace react::canopen
