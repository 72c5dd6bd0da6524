#include "react/canopen/node.hpp"

namespace react::canopen {

std::size_t pump(can::CanBus& bus, CanNode& node, std::chrono::nanoseconds timeout,
                 const std::function<TimeNs()>& clock, std::size_t max_items) {
  const std::size_t handled = pump_frames(bus, node, timeout, clock, max_items);
  node.update(clock());
  return handled;
}

std::size_t pump_frames(can::CanBus& bus, CanNode& node, std::chrono::nanoseconds timeout,
                        const std::function<TimeNs()>& clock, std::size_t max_items) {
  std::size_t handled = 0;
  std::chrono::nanoseconds wait = timeout;
  while (handled < max_items) {
    const can::Received received = bus.receive(wait);
    if (received.timed_out()) break;
    if (const can::CanFrame* frame = received.frame()) {
      node.on_frame(*frame, clock());
    } else if (const can::BusEvent* event = received.event()) {
      node.on_event(*event, clock());
    }
    ++handled;
    wait = std::chrono::nanoseconds::zero();  // then only what is already queued
  }
  return handled;
}

TimeNs steady_now() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

TimeNs system_now() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

}  // namespace react::canopen
