#pragma once

// Simulated time over real (or in-memory) CAN buses. Each endpoint is one CanBus object with the
// CanNodes behind it (the driver; the virtual drives). step(dt) advances the simulated clock,
// updates every node at the new time, then delivers every frame in flight, stamped with that
// time, until each bus has received everything the others sent, so the simulation behaves as if
// the bus were instantaneous whatever the transport's real latency. Waiting for datagrams takes
// real time, bounded by a generous limit; assertions are on simulated time only.
//
// Delivery is counted with BusStats: every frame an endpoint sends must be received (or
// filtered) by every other endpoint, which holds when the endpoints are the only participants
// of the bus (a unique UDP bus name per test; vcan interfaces used by one test at a time).

#include <chrono>
#include <functional>
#include <string>
#include <vector>

#include "react/can/bus.hpp"
#include "react/canopen/node.hpp"

namespace react::canopen::test {

inline constexpr TimeNs kMs = 1'000'000;
inline constexpr TimeNs kSecond = 1'000'000'000;
// Bounds how long waiting for frames in flight may take in real time; never a speed requirement.
inline constexpr std::chrono::seconds kGenerous{60};

struct Endpoint {
  can::CanBus* bus = nullptr;
  std::vector<CanNode*> nodes;
  // Called before the nodes' update() at each step (e.g. the agent's control loop).
  std::function<void(TimeNs)> before_update;
  // A frozen endpoint is a stalled process: no updates, no hooks; frames reaching it wait in
  // its bus (the socket's buffer) and are handed over, stamped with the time then, when it
  // resumes.
  bool frozen = false;
  // Frames for which this returns true are dropped before the nodes see them (lost frames).
  std::function<bool(const can::CanFrame&)> drop;
  std::size_t dropped = 0;
};

class SimHarness {
 public:
  explicit SimHarness(TimeNs start = 1'000 * kSecond) : now_(start) {}

  // Returns the endpoint's index.
  std::size_t add(can::CanBus& bus, std::vector<CanNode*> nodes);
  Endpoint& endpoint(std::size_t index) { return endpoints_.at(index); }

  TimeNs now() const { return now_; }

  // Delivers what is in flight at the current time (e.g. after a call on a node).
  void settle();
  // Advances by dt, delivers what waits, updates every node, delivers.
  void step(TimeNs dt = kMs);
  // Steps until `done()` holds (checked after each step) or `limit` of simulated time has
  // passed; returns whether it held.
  bool run_until(const std::function<bool()>& done, TimeNs limit, TimeNs dt = kMs);
  void run_for(TimeNs duration, TimeNs dt = kMs);

 private:
  std::uint64_t expected(std::size_t index) const;
  std::uint64_t received(std::size_t index) const;
  void dispatch(Endpoint& endpoint, const can::Received& item);

  TimeNs now_;
  std::vector<Endpoint> endpoints_;
};

// A bus name no other test process or test uses at the same time.
std::string unique_bus_name(const std::string& stem);

}  // namespace react::canopen::test
