#pragma once

#include <chrono>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

// The systemd service manager's notification protocol for Type=notify services (sd_notify(3),
// libsystemd): READY=1 once the process works, WATCHDOG=1 while it keeps working (WatchdogSec),
// STOPPING=1 when it shuts down, STATUS= for `systemctl status`. Outside systemd (no
// NOTIFY_SOCKET) nothing is sent, so the processes run the same from a shell.
namespace react::app {

class ServiceNotifier {
 public:
  // Reads NOTIFY_SOCKET, WATCHDOG_USEC and WATCHDOG_PID, which systemd sets (sd_watchdog_enabled).
  ServiceNotifier();

  bool enabled() const { return enabled_; }
  // The service's WatchdogSec for this process; nullopt when the watchdog is off.
  std::optional<std::chrono::microseconds> watchdog_interval() const { return watchdog_; }

  void ready(std::string_view status = {});  // READY=1 (and STATUS= when given)
  void status(std::string_view status);      // STATUS=...
  void watchdog();                           // WATCHDOG=1
  void stopping();                           // STOPPING=1

 private:
  void send(const std::string& state);

  bool enabled_ = false;
  std::optional<std::chrono::microseconds> watchdog_;
  bool warned_ = false;  // a failed send is logged once
};

// Feeds the watchdog from the loops a process runs (the agent's planning and control loops, the
// manager's and the sim_bridge's cycles), each counting its cycles: READY=1 once every loop has
// run, then WATCHDOG=1 at most every half WatchdogSec and only while every loop has run since
// the last ping. A stalled loop stops the pings and systemd restarts the service
// (service_test.cpp: LoopWatchdog.*).
class LoopWatchdog {
 public:
  LoopWatchdog(ServiceNotifier& notifier, std::vector<std::string> loops,
               std::string ready_status = {});

  // `cycles`: each loop's cycle count now, in the order of `loops`. Returns the first loop that
  // has not run since the last ping when a ping was due (no ping sent), else "".
  std::string_view update(std::span<const std::uint64_t> cycles,
                          std::chrono::steady_clock::time_point now);

  bool ready() const { return ready_; }
  std::uint64_t pings() const { return pings_; }
  // How often update() needs to be called: a quarter of WatchdogSec, at most `longest`.
  std::chrono::milliseconds period(std::chrono::milliseconds longest) const;

 private:
  ServiceNotifier& notifier_;
  std::vector<std::string> loops_;
  std::string ready_status_;
  std::vector<std::uint64_t> last_;  // the counts at the last ping (or READY=1)
  std::chrono::steady_clock::time_point last_ping_{};
  bool ready_ = false;
  std::uint64_t pings_ = 0;
};

}  // namespace react::app
