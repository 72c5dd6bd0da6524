// The error-frame decoder on frames built from the kernel's own constants (linux/can/error.h),
// as drivers send them (drivers/net/can/dev: can_change_state, can_bus_off, can_restart).

#include "react/can/event.hpp"

#include <gtest/gtest.h>
#include <linux/can.h>
#include <linux/can/error.h>

namespace react::can {
namespace {

using Data = std::array<std::uint8_t, 8>;

std::vector<EventKind> kinds(const std::vector<BusEvent>& events) {
  std::vector<EventKind> out;
  for (const BusEvent& event : events) out.push_back(event.kind);
  return out;
}

TEST(ErrorFrameDecoder, BusOff) {
  const auto events = decode_error_frame(CAN_ERR_BUSOFF, Data{}, BusState::kErrorPassive, 42);
  ASSERT_EQ(events.size(), 1U);
  EXPECT_EQ(events[0].kind, EventKind::kBusOff);
  EXPECT_EQ(events[0].state, BusState::kBusOff);
  EXPECT_EQ(events[0].stamp, 42);
  EXPECT_EQ(events[0].error_classes, CAN_ERR_BUSOFF);
  EXPECT_EQ(describe(events[0]), "bus-off");
}

TEST(ErrorFrameDecoder, ControllerStateChanges) {
  Data data{};
  data[1] = CAN_ERR_CRTL_TX_WARNING;
  auto events = decode_error_frame(CAN_ERR_CRTL, data, BusState::kErrorActive, 0);
  ASSERT_EQ(kinds(events), std::vector<EventKind>{EventKind::kErrorWarning});
  EXPECT_EQ(events[0].state, BusState::kErrorWarning);

  data[1] = CAN_ERR_CRTL_RX_PASSIVE;
  events = decode_error_frame(CAN_ERR_CRTL, data, BusState::kErrorWarning, 0);
  ASSERT_EQ(kinds(events), std::vector<EventKind>{EventKind::kErrorPassive});
  EXPECT_EQ(events[0].state, BusState::kErrorPassive);

  // Passive on one counter and warning on the other: the worse one is the state.
  data[1] = CAN_ERR_CRTL_TX_PASSIVE | CAN_ERR_CRTL_RX_WARNING;
  events = decode_error_frame(CAN_ERR_CRTL, data, BusState::kErrorActive, 0);
  ASSERT_EQ(kinds(events), std::vector<EventKind>{EventKind::kErrorPassive});

  data[1] = CAN_ERR_CRTL_ACTIVE;
  events = decode_error_frame(CAN_ERR_CRTL, data, BusState::kErrorPassive, 0);
  ASSERT_EQ(kinds(events), std::vector<EventKind>{EventKind::kErrorActive});
  EXPECT_EQ(events[0].state, BusState::kErrorActive);
}

TEST(ErrorFrameDecoder, RestartAfterBusOffReturnsToErrorActive) {
  const auto events = decode_error_frame(CAN_ERR_RESTARTED, Data{}, BusState::kBusOff, 0);
  ASSERT_EQ(kinds(events), std::vector<EventKind>{EventKind::kRestarted});
  EXPECT_EQ(events[0].state, BusState::kErrorActive);
}

TEST(ErrorFrameDecoder, TransmissionProblemsKeepTheState) {
  auto events = decode_error_frame(CAN_ERR_TX_TIMEOUT, Data{}, BusState::kErrorWarning, 0);
  ASSERT_EQ(kinds(events), std::vector<EventKind>{EventKind::kTxTimeout});
  EXPECT_EQ(events[0].state, BusState::kErrorWarning);

  events = decode_error_frame(CAN_ERR_ACK, Data{}, BusState::kErrorActive, 0);
  ASSERT_EQ(kinds(events), std::vector<EventKind>{EventKind::kNoAck});

  Data data{};
  data[0] = 12;
  events = decode_error_frame(CAN_ERR_LOSTARB, data, BusState::kErrorActive, 0);
  ASSERT_EQ(kinds(events), std::vector<EventKind>{EventKind::kArbitrationLost});
  EXPECT_EQ(describe(events[0]), "arbitration lost at bit 12");
}

TEST(ErrorFrameDecoder, ProtocolTransceiverAndOverflowDetails) {
  Data data{};
  data[1] = CAN_ERR_CRTL_RX_OVERFLOW;
  data[2] = CAN_ERR_PROT_STUFF;
  data[3] = CAN_ERR_PROT_LOC_DATA;
  data[4] = CAN_ERR_TRX_CANH_NO_WIRE;
  const auto events = decode_error_frame(CAN_ERR_CRTL | CAN_ERR_PROT | CAN_ERR_TRX, data,
                                         BusState::kErrorActive, 0);
  ASSERT_EQ(kinds(events),
            (std::vector<EventKind>{EventKind::kControllerOverflow, EventKind::kProtocolViolation,
                                    EventKind::kTransceiverError}));
  EXPECT_EQ(describe(events[0]), "controller buffer overflow (rx)");
  EXPECT_EQ(describe(events[1]), "protocol violation (type 0x04, location 0x0A)");
  EXPECT_EQ(describe(events[2]), "transceiver error (status 0x04)");
  for (const BusEvent& event : events) EXPECT_EQ(event.state, BusState::kErrorActive);
}

// What a typical controller driver sends on a bus error that pushes it to error passive:
// controller state, protocol details, the bus-error class and the counters.
TEST(ErrorFrameDecoder, CombinedFrameWithCounters) {
  Data data{};
  data[1] = CAN_ERR_CRTL_TX_PASSIVE;
  data[2] = CAN_ERR_PROT_BIT0 | CAN_ERR_PROT_TX;
  data[6] = 136;  // tx error counter
  data[7] = 3;    // rx error counter
  const auto events =
      decode_error_frame(CAN_ERR_CRTL | CAN_ERR_PROT | CAN_ERR_BUSERROR | CAN_ERR_CNT, data,
                         BusState::kErrorWarning, 7);
  ASSERT_EQ(kinds(events),
            (std::vector<EventKind>{EventKind::kErrorPassive, EventKind::kProtocolViolation,
                                    EventKind::kBusError}));
  for (const BusEvent& event : events) {
    EXPECT_EQ(event.state, BusState::kErrorPassive);
    EXPECT_EQ(event.tx_error_count, 136);
    EXPECT_EQ(event.rx_error_count, 3);
  }
  EXPECT_EQ(describe(events[0]), "error passive (tx errors 136, rx errors 3)");
}

TEST(ErrorFrameDecoder, BusOffThenRestartInOneFrame) {
  const auto events =
      decode_error_frame(CAN_ERR_BUSOFF | CAN_ERR_RESTARTED, Data{}, BusState::kErrorPassive, 0);
  ASSERT_EQ(kinds(events), (std::vector<EventKind>{EventKind::kBusOff, EventKind::kRestarted}));
  EXPECT_EQ(events[0].state, BusState::kBusOff);
  EXPECT_EQ(events[1].state, BusState::kErrorActive);
}

TEST(ErrorFrameDecoder, UnknownClassesAreStillReported) {
  const auto events = decode_error_frame(0x400, Data{}, BusState::kErrorActive, 0);
  ASSERT_EQ(kinds(events), std::vector<EventKind>{EventKind::kBusError});
  EXPECT_EQ(describe(events[0]), "bus error (unknown error classes 0x400)");
  // Counters only, or nothing at all: one event, never none.
  EXPECT_EQ(decode_error_frame(CAN_ERR_CNT, Data{}, BusState::kErrorActive, 0).size(), 1U);
  EXPECT_EQ(decode_error_frame(0, Data{}, BusState::kErrorActive, 0).size(), 1U);
  // A controller class with no status bit: nothing to report about it but it is not a crash.
  EXPECT_EQ(decode_error_frame(CAN_ERR_CRTL, Data{}, BusState::kErrorActive, 0).size(), 1U);
}

TEST(BusEvent, NamesEveryStateAndKind) {
  EXPECT_EQ(to_string(BusState::kBusOff), "bus-off");
  EXPECT_EQ(to_string(BusState::kDown), "down");
  EXPECT_EQ(to_string(EventKind::kInterfaceDown), "interface down");
  BusEvent dropped;
  dropped.kind = EventKind::kFramesDropped;
  dropped.dropped = 17;
  EXPECT_EQ(describe(dropped), "frames dropped (17)");
}

// The error frames simulators inject (CanBus::inject_error) decode into what their names say.
TEST(ErrorFrameFactories, DecodeIntoTheirEvents) {
  struct Case {
    ErrorFrame frame;
    EventKind kind;
    BusState state;
  };
  const std::vector<Case> cases = {
      {error_warning_frame(), EventKind::kErrorWarning, BusState::kErrorWarning},
      {error_passive_frame(), EventKind::kErrorPassive, BusState::kErrorPassive},
      {error_active_frame(), EventKind::kErrorActive, BusState::kErrorActive},
      {bus_off_frame(), EventKind::kBusOff, BusState::kBusOff},
      {restarted_frame(), EventKind::kRestarted, BusState::kErrorActive},
  };
  for (const Case& c : cases) {
    const auto events = decode_error_frame(c.frame, BusState::kErrorPassive, 7);
    ASSERT_EQ(events.size(), 1U) << to_string(c.kind);
    EXPECT_EQ(events[0].kind, c.kind);
    EXPECT_EQ(events[0].state, c.state);
    EXPECT_EQ(events[0].stamp, 7);
    EXPECT_EQ(events[0].tx_error_count, -1);
  }
  // As the kernel builds them.
  EXPECT_EQ(bus_off_frame().classes, CAN_ERR_BUSOFF);
  EXPECT_EQ(restarted_frame().classes, CAN_ERR_RESTARTED);
  EXPECT_EQ(error_passive_frame().classes, CAN_ERR_CRTL);
  EXPECT_EQ(error_passive_frame().data[1], CAN_ERR_CRTL_TX_PASSIVE);
  EXPECT_EQ(error_warning_frame().data[1], CAN_ERR_CRTL_TX_WARNING);
  EXPECT_EQ(error_active_frame().data[1], CAN_ERR_CRTL_ACTIVE);

  const ErrorFrame counted = error_passive_frame(300, 12);  // clamped to a byte
  EXPECT_EQ(counted.classes, static_cast<std::uint32_t>(CAN_ERR_CRTL | CAN_ERR_CNT));
  const auto events = decode_error_frame(counted, BusState::kErrorActive, 0);
  ASSERT_EQ(events.size(), 1U);
  EXPECT_EQ(events[0].tx_error_count, 255);
  EXPECT_EQ(events[0].rx_error_count, 12);
}

}  // namespace
}  // namespace react::can
