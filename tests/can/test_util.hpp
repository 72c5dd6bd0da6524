#pragma once

// Helpers shared by the CAN tests.

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <optional>
#include <string>
#include <vector>

#include "react/can/bus.hpp"

namespace react::can::test {

using namespace std::chrono_literals;

// Bounds how long a failure takes to show on a loaded machine; never a speed requirement.
inline constexpr auto kGenerous = std::chrono::seconds(60);

// A UDP bus name no other test process uses at the same time.
inline std::string unique_bus_name(const std::string& stem) {
  static std::atomic<int> counter{0};
  return stem + "-" + std::to_string(::getpid()) + "-" + std::to_string(counter++);
}

inline BusOptions udp_options(const std::string& name) {
  BusOptions options;
  options.kind = BusKind::kUdp;
  options.interface = name;
  return options;
}

inline std::unique_ptr<CanBus> open_or_die(const BusOptions& options) {
  auto bus = open_bus(options);
  if (!bus.ok()) throw std::runtime_error(bus.error().message);
  return std::move(bus).value();
}

// The next frame, skipping events (collected into `events` if given); nullopt on timeout.
inline std::optional<CanFrame> next_frame(CanBus& bus, std::chrono::nanoseconds timeout = kGenerous,
                                          std::vector<BusEvent>* events = nullptr) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (true) {
    const auto left = deadline - std::chrono::steady_clock::now();
    if (left <= std::chrono::nanoseconds::zero()) return std::nullopt;
    Received received = bus.receive(left);
    if (const CanFrame* frame = received.frame()) return *frame;
    if (const BusEvent* event = received.event(); event != nullptr && events != nullptr) {
      events->push_back(*event);
    }
  }
}

// The next event, skipping frames; nullopt on timeout.
inline std::optional<BusEvent> next_event(CanBus& bus,
                                          std::chrono::nanoseconds timeout = kGenerous) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (true) {
    const auto left = deadline - std::chrono::steady_clock::now();
    if (left <= std::chrono::nanoseconds::zero()) return std::nullopt;
    Received received = bus.receive(left);
    if (const BusEvent* event = received.event()) return *event;
  }
}

// A marker frame tests send last: once it arrives, everything sent before it by the same sender
// has arrived too (frames from one sender keep their order).
inline CanFrame marker(std::uint8_t n = 0) { return make_frame(0x7FE, {0x4D, n}).value(); }

}  // namespace react::can::test
