#pragma once

// Internal to react_canopen: the driver's view of one drive. It keeps what the drive last
// reported (heartbeat, TPDO1, EMCY), runs its SDO configuration script over an SdoClient, and
// makes its RPDO1s (controlword toward the goal, set-point handshake). Sans-I/O: frames to send
// go through the `send` function the driver gives it.

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "react/canopen/cia402.hpp"
#include "react/canopen/driver.hpp"
#include "react/canopen/emcy.hpp"
#include "react/canopen/nmt.hpp"
#include "react/canopen/pdo.hpp"
#include "react/canopen/sdo_client.hpp"

namespace react::canopen {

class DriveLink {
 public:
  using SendFn = std::function<void(const Result<can::CanFrame>&)>;

  DriveLink(DriveKind kind, NodeId node, const Cia402DriverOptions& options, SendFn send);

  DriveKind kind() const { return status_.kind; }
  NodeId node() const { return status_.node; }
  const DriveStatus& status() const { return status_; }
  // "traction drive (node 1)".
  const std::string& name() const { return name_; }

  // A new bring-up: forget what the drive said, drop the running SDO transfer.
  void begin_session();

  // Feedback.
  void on_heartbeat(const Heartbeat& heartbeat, TimeNs now);
  void on_tpdo(const Tpdo1& pdo, TimeNs now);
  void on_emcy(const Emergency& emergency, TimeNs now);
  bool booted() const { return booted_; }
  // NMT start was sent: wait for a fresh operational heartbeat.
  void expect_operational() { status_.nmt = NmtState::kPreOperational; }

  // SDO configuration: start() the script, then feed responses and call configure() regularly.
  void start_configuration(TimeNs now);
  void on_sdo_frame(const can::CanFrame& frame, TimeNs now);
  void configure(TimeNs now);
  bool configured() const { return configured_; }
  const std::optional<std::string>& configuration_error() const { return configuration_error_; }

  // Heartbeat consumer: watch from `now` on (as if a heartbeat had come then); check() returns
  // true once when the heartbeat is newly lost.
  void watch_heartbeat(TimeNs now);
  bool check_heartbeat(TimeNs now, TimeNs timeout);

  // The next RPDO1 toward `goal`. `target` is the commanded velocity [counts/s] or position
  // [counts]; with `hold`, a steering drive keeps its position instead (no command yet).
  Rpdo1 make_rpdo(DriveGoal goal, double target, bool hold);
  // A shutdown RPDO1 (orderly stop).
  Rpdo1 make_shutdown_rpdo();

  // Fault reset: raise controlword bit 7 (edge) while the drive is in Fault.
  void request_fault_reset(TimeNs now, TimeNs timeout);
  // True once if a requested fault reset did not take within its timeout.
  bool fault_reset_failed(TimeNs now);

  // Whether the drive was in operation enabled in this session and has left it without a
  // fault (and is not meant to: the driver asks with the goal).
  bool dropped_out() const;

 private:
  struct ConfigItem {
    SdoRequest request;
    std::uint8_t size = 0;                // expected upload size
    std::optional<std::uint32_t> expect;  // an upload's expected value (after the mask)
    std::uint32_t mask = 0xFFFFFFFF;
    std::string what;  // names the entry in errors
  };

  void build_script(const Cia402DriverOptions& options);
  void write(ObjectAddress address, SdoData data, std::string what);
  void check(ObjectAddress address, std::uint8_t size, std::uint32_t expect, std::string what,
             std::uint32_t mask = 0xFFFFFFFF);
  void handle(const SdoStep& step);

  DriveStatus status_;
  std::string name_;
  SendFn send_;
  SdoClient sdo_;
  std::vector<ConfigItem> script_;
  std::size_t next_item_ = 0;
  bool configured_ = false;
  std::optional<std::string> configuration_error_;
  bool booted_ = false;

  bool watching_ = false;
  TimeNs heard_at_ = 0;

  std::uint16_t previous_controlword_ = 0;
  SetPointHandshake handshake_;
  bool was_enabled_ = false;
  bool reset_pending_ = false;
  bool reset_edge_sent_ = false;
  TimeNs reset_deadline_ = 0;
};

}  // namespace react::canopen
