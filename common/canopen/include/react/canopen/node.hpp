#pragma once

#include <chrono>
#include <cstddef>
#include <functional>

#include "react/can/bus.hpp"
#include "react/core/time.hpp"

// What the master driver and the virtual drives have in common: a participant on a CAN bus that
// is driven from outside with explicit time. It never waits, sleeps, reads a clock or starts a
// thread; whoever owns the loop hands it frames and bus events as they arrive and calls update()
// regularly, and it sends what is due then. Tests drive a simulated clock; processes the system
// clock, with pump() below.
namespace react::canopen {

class CanNode {
 public:
  virtual ~CanNode() = default;

  // A frame received from the bus at `now`.
  virtual void on_frame(const can::CanFrame& frame, TimeNs now) = 0;
  // A bus event (bus-off, error passive, interface down...) observed at `now`.
  virtual void on_event(const can::BusEvent& event, TimeNs now) = 0;
  // Time has advanced to `now` (never backwards): send what is due, check timeouts.
  virtual void update(TimeNs now) = 0;

 protected:
  CanNode() = default;
  CanNode(const CanNode&) = default;
  CanNode& operator=(const CanNode&) = default;
};

// For a process loop: waits up to `timeout` for the first frame or event on `bus`, hands it and
// everything else already queued (up to `max_items`) to `node`, stamped with `clock()`, then
// calls node.update(clock()). Returns the number of frames and events handed over.
std::size_t pump(can::CanBus& bus, CanNode& node, std::chrono::nanoseconds timeout,
                 const std::function<TimeNs()>& clock, std::size_t max_items = 64);
// pump() without the update(): for a loop that has something to do between the frames and the
// update (the agent commands the driver there, so that an RPDO cycle falling due at the same
// time carries the new command instead of going out with the old one just before it).
std::size_t pump_frames(can::CanBus& bus, CanNode& node, std::chrono::nanoseconds timeout,
                        const std::function<TimeNs()>& clock, std::size_t max_items = 64);

// The system clock in ns (DESIGN.md: every stamp is system time), for pump().
TimeNs system_now();
// A steady clock in ns, for protocol timeouts that must not jump with the system clock (the
// drivers' and drives' time base in processes).
TimeNs steady_now();

}  // namespace react::canopen
