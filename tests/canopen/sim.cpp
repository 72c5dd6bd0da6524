#include "sim.hpp"

#include <unistd.h>

#include <atomic>
#include <stdexcept>

namespace react::canopen::test {

std::size_t SimHarness::add(can::CanBus& bus, std::vector<CanNode*> nodes) {
  Endpoint endpoint;
  endpoint.bus = &bus;
  endpoint.nodes = std::move(nodes);
  endpoints_.push_back(std::move(endpoint));
  return endpoints_.size() - 1;
}

std::uint64_t SimHarness::expected(std::size_t index) const {
  std::uint64_t sum = 0;
  for (std::size_t i = 0; i < endpoints_.size(); ++i) {
    if (i != index) sum += endpoints_[i].bus->stats().frames_sent;
  }
  return sum;
}

std::uint64_t SimHarness::received(std::size_t index) const {
  const can::BusStats stats = endpoints_[index].bus->stats();
  return stats.frames_received + stats.filtered + stats.dropped;
}

void SimHarness::dispatch(Endpoint& endpoint, const can::Received& item) {
  if (const can::CanFrame* frame = item.frame()) {
    if (endpoint.drop && endpoint.drop(*frame)) {
      ++endpoint.dropped;
      return;
    }
    for (CanNode* node : endpoint.nodes) node->on_frame(*frame, now_);
  } else if (const can::BusEvent* event = item.event()) {
    for (CanNode* node : endpoint.nodes) node->on_event(*event, now_);
  }
}

void SimHarness::settle() {
  const auto deadline = std::chrono::steady_clock::now() + kGenerous;
  while (true) {
    // Everything already queued, everywhere (handling it may send more).
    for (Endpoint& endpoint : endpoints_) {
      if (endpoint.frozen) continue;
      while (true) {
        const can::Received item = endpoint.bus->receive(std::chrono::nanoseconds::zero());
        if (item.timed_out()) break;
        dispatch(endpoint, item);
      }
    }
    std::size_t waiting = endpoints_.size();
    for (std::size_t i = 0; i < endpoints_.size(); ++i) {
      if (!endpoints_[i].frozen && received(i) < expected(i)) {
        waiting = i;
        break;
      }
    }
    if (waiting == endpoints_.size()) return;  // nothing in flight
    if (std::chrono::steady_clock::now() > deadline) {
      throw std::runtime_error("SimHarness: frames sent were not received within 60 s");
    }
    // Something is in flight: wait for it (real time) on the bus that lacks it.
    const can::Received item = endpoints_[waiting].bus->receive(std::chrono::milliseconds(5));
    if (!item.timed_out()) dispatch(endpoints_[waiting], item);
  }
}

void SimHarness::step(TimeNs dt) {
  now_ += dt;
  // What waits for an endpoint that just resumed comes first, as a process reads its socket
  // before it works (nothing waits otherwise).
  settle();
  for (Endpoint& endpoint : endpoints_) {
    if (endpoint.frozen) continue;
    if (endpoint.before_update) endpoint.before_update(now_);
    for (CanNode* node : endpoint.nodes) node->update(now_);
  }
  settle();
}

bool SimHarness::run_until(const std::function<bool()>& done, TimeNs limit, TimeNs dt) {
  const TimeNs end = now_ + limit;
  while (now_ < end) {
    step(dt);
    if (done()) return true;
  }
  return done();
}

void SimHarness::run_for(TimeNs duration, TimeNs dt) {
  const TimeNs end = now_ + duration;
  while (now_ < end) step(dt);
}

std::string unique_bus_name(const std::string& stem) {
  static std::atomic<int> counter{0};
  return "co-" + stem + "-" + std::to_string(::getpid()) + "-" + std::to_string(counter++);
}

}  // namespace react::canopen::test
