#include "react/app/service.hpp"

#include <spdlog/spdlog.h>
#include <systemd/sd-daemon.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <stdexcept>

namespace react::app {

ServiceNotifier::ServiceNotifier() {
  const char* socket = std::getenv("NOTIFY_SOCKET");
  enabled_ = socket != nullptr && *socket != '\0';
  std::uint64_t usec = 0;
  if (enabled_ && sd_watchdog_enabled(0, &usec) > 0 && usec > 0) {
    watchdog_ = std::chrono::microseconds(usec);
  }
}

void ServiceNotifier::send(const std::string& state) {
  if (!enabled_) return;
  const int sent = sd_notify(0, state.c_str());
  if (sent < 0 && !warned_) {
    warned_ = true;
    spdlog::warn("sd_notify to $NOTIFY_SOCKET failed: {}", std::strerror(-sent));
  }
}

void ServiceNotifier::ready(std::string_view status) {
  send(status.empty() ? std::string("READY=1") : "READY=1\nSTATUS=" + std::string(status));
}

void ServiceNotifier::status(std::string_view status) { send("STATUS=" + std::string(status)); }

void ServiceNotifier::watchdog() { send("WATCHDOG=1"); }

void ServiceNotifier::stopping() { send("STOPPING=1"); }

LoopWatchdog::LoopWatchdog(ServiceNotifier& notifier, std::vector<std::string> loops,
                           std::string ready_status)
    : notifier_(notifier),
      loops_(std::move(loops)),
      ready_status_(std::move(ready_status)),
      last_(loops_.size(), 0) {
  if (loops_.empty()) throw std::invalid_argument("LoopWatchdog: no loops");
}

std::string_view LoopWatchdog::update(std::span<const std::uint64_t> cycles,
                                      std::chrono::steady_clock::time_point now) {
  if (cycles.size() != loops_.size()) {
    throw std::invalid_argument("LoopWatchdog: " + std::to_string(cycles.size()) +
                                " cycle counts for " + std::to_string(loops_.size()) + " loops");
  }
  const auto stalled = std::mismatch(
      cycles.begin(), cycles.end(), last_.begin(),
      [](std::uint64_t now_count, std::uint64_t last_count) { return now_count > last_count; });
  const bool all_ran = stalled.first == cycles.end();
  if (!ready_) {
    // READY=1 once every loop has run at least once (its count above 0, where last_ starts).
    if (!all_ran) return "";
    ready_ = true;
    notifier_.ready(ready_status_);
    std::copy(cycles.begin(), cycles.end(), last_.begin());
    last_ping_ = now;
    return "";
  }
  const auto interval = notifier_.watchdog_interval();
  if (!interval || now - last_ping_ < *interval / 2) return "";
  if (!all_ran) return loops_[static_cast<std::size_t>(stalled.first - cycles.begin())];
  notifier_.watchdog();
  ++pings_;
  std::copy(cycles.begin(), cycles.end(), last_.begin());
  last_ping_ = now;
  return "";
}

std::chrono::milliseconds LoopWatchdog::period(std::chrono::milliseconds longest) const {
  const auto interval = notifier_.watchdog_interval();
  if (!interval) return longest;
  return std::clamp(std::chrono::duration_cast<std::chrono::milliseconds>(*interval / 4),
                    std::chrono::milliseconds(1), longest);
}

}  // namespace react::app
