#pragma once

// An in-memory CanBus for pure logic tests: every bus made from one hub receives what the others
// send (not its own), at once and in order, with SocketCAN's counters. Tests can inject bus
// events and make send() fail. Single-threaded; receive() never waits.

#include <deque>
#include <memory>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "react/can/bus.hpp"

namespace react::canopen::test {

class LoopbackHub;

class LoopbackBus final : public can::CanBus {
 public:
  LoopbackBus(std::shared_ptr<LoopbackHub> hub, std::string name);
  ~LoopbackBus() override;

  can::Result<bool> send(const can::CanFrame& frame) override;
  // As the default (frame by one), and records the batch.
  can::Result<bool> send_batch(std::span<const can::CanFrame> frames) override {
    batches.emplace_back(frames.begin(), frames.end());
    return CanBus::send_batch(frames);
  }
  can::Received receive(std::chrono::nanoseconds timeout) override;
  can::Result<bool> set_filters(std::span<const can::CanFilter> filters) override;
  can::BusState state() const override { return state_; }
  can::BusStats stats() const override { return stats_; }
  can::BusKind kind() const override { return can::BusKind::kUdp; }
  const std::string& interface() const override { return name_; }

  // Queues `event` for this bus's receive() and takes on its state.
  void inject_event(const can::BusEvent& event);
  // While set, send() fails with this error (and delivers nothing).
  void fail_sends(std::optional<can::Error> error) { send_error_ = std::move(error); }

  // Every send_batch() so far, with its frames.
  std::vector<std::vector<can::CanFrame>> batches;

 private:
  friend class LoopbackHub;
  void deliver(const can::CanFrame& frame);

  std::shared_ptr<LoopbackHub> hub_;
  std::string name_;
  std::vector<can::CanFilter> filters_ = {can::CanFilter::all()};
  std::deque<std::variant<can::CanFrame, can::BusEvent>> queue_;
  can::BusState state_ = can::BusState::kErrorActive;
  can::BusStats stats_;
  std::optional<can::Error> send_error_;
};

class LoopbackHub {
 public:
  // A new participant on this hub.
  static std::unique_ptr<LoopbackBus> open(const std::shared_ptr<LoopbackHub>& hub) {
    return std::make_unique<LoopbackBus>(hub, "loopback");
  }

 private:
  friend class LoopbackBus;
  std::vector<LoopbackBus*> members_;
};

inline LoopbackBus::LoopbackBus(std::shared_ptr<LoopbackHub> hub, std::string name)
    : hub_(std::move(hub)), name_(std::move(name)) {
  hub_->members_.push_back(this);
}

inline LoopbackBus::~LoopbackBus() {
  auto& members = hub_->members_;
  std::erase(members, this);
}

inline can::Result<bool> LoopbackBus::send(const can::CanFrame& frame) {
  if (send_error_) {
    ++stats_.send_errors;
    return *send_error_;
  }
  if (auto valid = can::validate(frame); !valid) {
    ++stats_.send_errors;
    return valid.error();
  }
  for (LoopbackBus* member : hub_->members_) {
    if (member != this) member->deliver(frame);
  }
  ++stats_.frames_sent;
  return true;
}

inline void LoopbackBus::deliver(const can::CanFrame& frame) {
  if (!can::matches_any(filters_, frame)) {
    ++stats_.filtered;
    return;
  }
  queue_.emplace_back(frame);
}

inline can::Received LoopbackBus::receive(std::chrono::nanoseconds /*timeout*/) {
  can::Received received;
  if (queue_.empty()) return received;
  auto item = std::move(queue_.front());
  queue_.pop_front();
  if (auto* frame = std::get_if<can::CanFrame>(&item)) {
    ++stats_.frames_received;
    received.item = *frame;
  } else {
    received.item = std::get<can::BusEvent>(item);
  }
  return received;
}

inline can::Result<bool> LoopbackBus::set_filters(std::span<const can::CanFilter> filters) {
  if (auto valid = can::validate_filters(filters); !valid) return valid.error();
  filters_.assign(filters.begin(), filters.end());
  return true;
}

inline void LoopbackBus::inject_event(const can::BusEvent& event) {
  state_ = event.state;
  queue_.emplace_back(event);
}

}  // namespace react::canopen::test
