#pragma once

// A test's own participant on a bus: records every frame and event it receives, sends frames.

#include <gtest/gtest.h>

#include <vector>

#include "react/can/bus.hpp"
#include "react/canopen/node.hpp"

namespace react::canopen::test {

class Probe final : public CanNode {
 public:
  explicit Probe(can::CanBus& bus) : bus_(bus) {}

  struct Seen {
    TimeNs at = 0;
    can::CanFrame frame;
  };

  void on_frame(const can::CanFrame& frame, TimeNs now) override { seen.push_back({now, frame}); }
  void on_event(const can::BusEvent& event, TimeNs /*now*/) override { events.push_back(event); }
  void update(TimeNs /*now*/) override {}

  void send(const can::CanFrame& frame) {
    auto sent = bus_.send(frame);
    ASSERT_TRUE(sent.ok()) << sent.error().message;
  }
  void send(std::uint32_t id, std::initializer_list<std::uint8_t> data) {
    send(can::make_frame(id, data).value());
  }

  // The frames with identifier `id` seen so far.
  std::vector<Seen> with_id(std::uint32_t id) const {
    std::vector<Seen> out;
    for (const Seen& s : seen) {
      if (s.frame.id == id) out.push_back(s);
    }
    return out;
  }
  std::size_t count(std::uint32_t id) const { return with_id(id).size(); }
  // The last frame with `id`; fails the test if there is none.
  can::CanFrame last(std::uint32_t id) const {
    const auto frames = with_id(id);
    if (frames.empty()) {
      ADD_FAILURE() << "no frame with id 0x" << std::hex << id;
      return {};
    }
    return frames.back().frame;
  }
  void clear() { seen.clear(); }

  std::vector<Seen> seen;
  std::vector<can::BusEvent> events;

 private:
  can::CanBus& bus_;
};

}  // namespace react::canopen::test
