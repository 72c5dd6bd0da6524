// The driver's logic over the in-memory loopback bus: what it sends during bring-up, how it
// copes with missing or misconfigured drives, lost frames, lost heartbeats, bus events, send
// failures, quick stop, stop and fault resets that fail. (The named scenarios run over
// the UDP bus in scenario_test.cpp and over vcan in vcan_test.cpp.)

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "loopback_bus.hpp"
#include "probe.hpp"
#include "react/can/filter.hpp"
#include "react/canopen/emcy.hpp"
#include "react/canopen/nmt.hpp"
#include "react/canopen/objects.hpp"
#include "rig.hpp"

namespace react::canopen::test {
namespace {

using namespace driver_fault;

can::CanFrame frame(std::uint32_t id, std::initializer_list<std::uint8_t> data) {
  return can::make_frame(id, data).value();
}

// A rig on a loopback hub, with a probe that sees every frame on the bus.
struct ProbedRig {
  explicit ProbedRig(RigOptions options = default_rig_options())
      : hub(std::make_shared<LoopbackHub>()),
        rig([h = hub] { return LoopbackHub::open(h); }, options),
        probe_bus(LoopbackHub::open(hub)),
        probe(*probe_bus) {
    rig.sim.add(*probe_bus, {&probe});
  }
  LoopbackBus& master_bus() { return static_cast<LoopbackBus&>(*rig.master_bus); }
  const DriverStatus& status() const { return rig.driver->status(); }

  std::shared_ptr<LoopbackHub> hub;
  Rig rig;
  std::unique_ptr<LoopbackBus> probe_bus;
  Probe probe;
};

RigOptions fast_retry_options() {
  RigOptions options = default_rig_options();
  options.driver.bringup_timeout = 200 * kMs;
  options.driver.retry_delay = 300 * kMs;
  return options;
}

TEST(DriverOptions, AreValidated) {
  Cia402DriverOptions options;
  EXPECT_TRUE(validate(options).ok());
  const auto error = [](auto change) {
    Cia402DriverOptions o;
    change(o);
    auto result = validate(o);
    return result.ok() ? std::string("(valid)") : result.error().message;
  };
  EXPECT_EQ(error([](auto& o) { o.steering_node = 1; }),
            "CiA 402 driver options: traction_node and steering_node must differ");
  EXPECT_EQ(error([](auto& o) { o.master_node = 2; }),
            "CiA 402 driver options: master_node must differ from the drives' node ids");
  EXPECT_EQ(error([](auto& o) { o.traction_node = 0; }),
            "CiA 402 driver options: traction_node must be 1..127");
  EXPECT_EQ(error([](auto& o) { o.traction.wheel_radius = 0.0; }),
            "CiA 402 driver options: wheel_radius must be finite and > 0, got 0.000000");
  EXPECT_EQ(error([](auto& o) { o.max_steering_angle = 2.0; }),
            "CiA 402 driver options: max_steering_angle must be in (0, pi/2)");
  EXPECT_EQ(error([](auto& o) { o.heartbeat_timeout = o.heartbeat_period; }),
            "CiA 402 driver options: heartbeat_timeout must be > heartbeat_period");
  EXPECT_EQ(error([](auto& o) { o.heartbeat_period = 1'500'000; }),
            "CiA 402 driver options: heartbeat_period must be a whole number of ms in 1..65535 "
            "ms");
  EXPECT_EQ(error([](auto& o) { o.abort_connection_option = 0; }),
            "CiA 402 driver options: abort_connection_option must be 1, 2 or 3");
  options.max_speed = -1.0;
  auto hub = std::make_shared<LoopbackHub>();
  auto bus = LoopbackHub::open(hub);
  EXPECT_THROW(Cia402Driver(*bus, options), std::invalid_argument);
}

TEST(DriverFilters, PassExactlyWhatTheDriverReads) {
  const auto filters = driver_filters(Cia402DriverOptions{});
  EXPECT_EQ(filters.size(), 8U);
  for (const std::uint32_t id : {0x701U, 0x702U, 0x581U, 0x582U, 0x181U, 0x182U, 0x081U, 0x082U}) {
    EXPECT_TRUE(can::matches_any(filters, frame(id, {}))) << std::hex << id;
  }
  for (const std::uint32_t id : {0x000U, 0x080U, 0x601U, 0x201U, 0x77FU, 0x703U, 0x281U}) {
    EXPECT_FALSE(can::matches_any(filters, frame(id, {}))) << std::hex << id;
  }
}

TEST(Driver, BringUpOnTheWire) {
  ProbedRig r;
  ASSERT_TRUE(r.rig.bring_up()) << r.status().last_error;
  const auto& seen = r.probe.seen;
  ASSERT_GE(seen.size(), 4U);
  // Our heartbeat, then NMT reset node to each drive (addressed, not broadcast).
  EXPECT_EQ(seen[0].frame, frame(0x77F, {0x05}));
  EXPECT_EQ(seen[1].frame, frame(0x000, {0x81, 0x01}));
  EXPECT_EQ(seen[2].frame, frame(0x000, {0x81, 0x02}));
  // Every SDO request of the configuration, per drive, in order; the heartbeat consumer last.
  std::vector<SdoRequest> traction;
  for (const auto& s : r.probe.with_id(0x601))
    traction.push_back(decode_sdo_request(s.frame).value());
  ASSERT_GE(traction.size(), 10U);
  EXPECT_EQ(traction.front().address, od::kDeviceType);
  const SdoRequest& last = traction.back();
  EXPECT_EQ(last.address, od::kConsumerHeartbeat1);
  EXPECT_EQ(last.data.as_unsigned(), 0x007F003CU);  // node 0x7F, 60 ms
  bool wrote_mode = false;
  for (const SdoRequest& request : traction) {
    if (request.address == od::kModesOfOperation) {
      EXPECT_EQ(request.data.as_signed(), 3);
      wrote_mode = true;
    }
  }
  EXPECT_TRUE(wrote_mode);
  // NMT start to each drive after their configuration.
  const auto nmt = r.probe.with_id(0x000);
  ASSERT_EQ(nmt.size(), 4U);
  EXPECT_EQ(nmt[2].frame, frame(0x000, {0x01, 0x01}));
  EXPECT_EQ(nmt[3].frame, frame(0x000, {0x01, 0x02}));
  EXPECT_GT(nmt[2].at, r.probe.with_id(0x601).back().at - 1);
  // The 402 bring-up on RPDO1: shutdown, switch on, enable operation.
  std::vector<std::uint16_t> controlwords;
  for (const auto& s : r.probe.with_id(0x201)) {
    const std::uint16_t cw = decode_rpdo1(s.frame).value().controlword;
    if (controlwords.empty() || controlwords.back() != cw) controlwords.push_back(cw);
  }
  EXPECT_EQ(controlwords, (std::vector<std::uint16_t>{0x06, 0x07, 0x0F}));
  // Our heartbeat every 20 ms.
  r.probe.clear();
  r.rig.sim.run_for(200 * kMs);
  EXPECT_EQ(r.probe.count(0x77F), 10U);
  EXPECT_EQ(r.probe.count(0x201), 20U);  // an RPDO every 10 ms
}

TEST(Driver, RetriesWhenADriveIsMissing) {
  ProbedRig r(fast_retry_options());
  r.rig.traction->power_on(r.rig.sim.now());
  r.rig.driver->start(r.rig.sim.now());
  ASSERT_TRUE(
      r.rig.sim.run_until([&] { return r.status().phase == DriverPhase::kRetryWait; }, kSecond));
  EXPECT_NE(r.status().faults & kBringUpFailed, 0U);
  EXPECT_EQ(r.status().text,
            "bring-up failed: steering drive (node 2) sent no boot-up message within 200 ms of "
            "NMT reset node");
  // It comes: the next attempt succeeds.
  r.rig.steering->power_on(r.rig.sim.now());
  ASSERT_TRUE(r.rig.sim.run_until([&] { return r.status().ready; }, kSecond));
  EXPECT_EQ(r.status().faults, 0U) << r.status().text;
  EXPECT_NE(r.status().latched_faults & kBringUpFailed, 0U);
  EXPECT_EQ(r.status().bringups, 1U);
}

TEST(Driver, ReportsADriveThatIsNotWhatItExpects) {
  RigOptions options = fast_retry_options();
  options.traction.kind = DriveKind::kSteering;  // the wrong drive on node 1
  ProbedRig r(options);
  r.rig.traction->power_on(r.rig.sim.now());
  r.rig.steering->power_on(r.rig.sim.now());
  r.rig.driver->start(r.rig.sim.now());
  ASSERT_TRUE(
      r.rig.sim.run_until([&] { return r.status().phase == DriverPhase::kRetryWait; }, kSecond));
  EXPECT_EQ(r.status().text,
            "bring-up failed: configuration: traction drive (node 1): RPDO1 mapping entry 2 "
            "(target velocity 0x60FF) 0x1600:02 is 0x607A0020, expected 0x60FF0020");
}

TEST(Driver, ReportsAnSdoAbort) {
  ProbedRig r(fast_retry_options());
  // A drive that refuses the mode: answer 0x6060 with an abort instead of the drive.
  r.rig.sim.endpoint(r.rig.drives).drop = [](const can::CanFrame& f) {
    return f.id == 0x602 && f.data[1] == 0x60 && f.data[2] == 0x60;
  };
  r.rig.traction->power_on(r.rig.sim.now());
  r.rig.steering->power_on(r.rig.sim.now());
  r.rig.driver->start(r.rig.sim.now());
  ASSERT_TRUE(r.rig.sim.run_until(
      [&] {
        return r.probe.count(0x602) > 0 && r.probe.with_id(0x602).back().frame.data[1] == 0x60;
      },
      kSecond));
  r.probe.send(encode(SdoResponse::abort(2, od::kModesOfOperation, kAbortInvalidValue)).value());
  r.rig.sim.settle();
  EXPECT_EQ(r.status().phase, DriverPhase::kRetryWait);
  EXPECT_EQ(r.status().text,
            "bring-up failed: configuration: steering drive (node 2): modes of operation: SDO "
            "write 0x6060:00 to node 2: aborted by the server: 0x06090030 (invalid value for "
            "parameter (download only))");
}

TEST(Driver, LostSdoResponsesAreRetried) {
  ProbedRig r(fast_retry_options());
  int lost = 0;
  r.rig.sim.endpoint(r.rig.master).drop = [&](const can::CanFrame& f) {
    return f.id == 0x581 && lost++ < 2;  // the first two responses of node 1
  };
  ASSERT_TRUE(r.rig.bring_up()) << r.status().last_error;
  EXPECT_EQ(r.rig.sim.endpoint(r.rig.master).dropped, 2U);
  EXPECT_EQ(r.status().faults, 0U);

  // All of node 2's responses lost: three attempts, then the bring-up fails.
  RigOptions patient = default_rig_options();
  patient.driver.retry_delay = 5 * kSecond;
  ProbedRig silent(patient);
  silent.rig.sim.endpoint(silent.rig.master).drop = [](const can::CanFrame& f) {
    return f.id == 0x582;
  };
  EXPECT_FALSE(silent.rig.bring_up(kSecond));
  EXPECT_NE(silent.status().latched_faults & kBringUpFailed, 0U);
  EXPECT_NE(silent.status().last_error.find(
                "steering drive (node 2): device type (profile CiA 402 in the low word): SDO read "
                "0x1000:00 from node 2: no response within 100 ms (3 attempts)"),
            std::string::npos)
      << silent.status().last_error;
}

TEST(Driver, ReportsALostDriveAndBringsItBack) {
  ProbedRig r;
  ASSERT_TRUE(r.rig.bring_up());
  r.rig.control(0.2, 0.0);
  r.rig.sim.run_for(200 * kMs);
  r.rig.steering->power_off(r.rig.sim.now());
  const TimeNs off_at = r.rig.sim.now();
  ASSERT_TRUE(
      r.rig.sim.run_until([&] { return (r.status().faults & kHeartbeatLost) != 0; }, kSecond));
  EXPECT_LE(r.rig.sim.now() - off_at, 61 * kMs);
  EXPECT_NE(r.status().text.find("steering drive (node 2): heartbeat lost"), std::string::npos)
      << r.status().text;
  EXPECT_NE(r.status().last_error.find("steering drive (node 2): heartbeat lost (none for"),
            std::string::npos);
  EXPECT_FALSE(r.status().traction.heartbeat_lost);
  // Powered again: boot-up, so it lost its configuration: bring-up starts over.
  r.rig.steering->power_on(r.rig.sim.now());
  ASSERT_TRUE(r.rig.sim.run_until([&] { return r.status().ready; }, kSecond));
  EXPECT_NE(r.status().latched_faults & kDriveReset, 0U);
  EXPECT_EQ(r.status().bringups, 2U);
  EXPECT_EQ(r.status().faults, 0U) << r.status().text;
}

TEST(Driver, RestartsADriveThatLeftOperational) {
  ProbedRig r;
  ASSERT_TRUE(r.rig.bring_up());
  r.rig.control(0.2, 0.0);
  r.rig.sim.run_for(100 * kMs);
  NmtMessage pre;
  pre.command = NmtCommand::kEnterPreOperational;
  pre.node = 1;
  r.probe.send(encode(pre).value());
  r.rig.sim.settle();
  EXPECT_EQ(r.rig.traction->nmt_state(), VirtualNmtState::kPreOperational);
  ASSERT_TRUE(r.rig.sim.run_until(
      [&] { return r.rig.traction->nmt_state() == VirtualNmtState::kOperational; }, kSecond));
  EXPECT_EQ(r.status().last_error,
            "traction drive (node 1) reported pre-operational; NMT start sent");
  EXPECT_TRUE(r.status().ready);
}

TEST(Driver, ReportsBusEvents) {
  ProbedRig r;
  ASSERT_TRUE(r.rig.bring_up());
  can::BusEvent event;
  event.kind = can::EventKind::kBusOff;
  event.state = can::BusState::kBusOff;
  r.master_bus().inject_event(event);
  r.rig.sim.step();
  EXPECT_NE(r.status().faults & kBusOff, 0U);
  EXPECT_NE(r.status().text.find("CAN bus-off"), std::string::npos) << r.status().text;
  EXPECT_EQ(r.status().last_error, "CAN bus-off");
  event.kind = can::EventKind::kRestarted;
  event.state = can::BusState::kErrorActive;
  r.master_bus().inject_event(event);
  r.rig.sim.step();
  EXPECT_EQ(r.status().faults & kBusOff, 0U);
  EXPECT_NE(r.status().latched_faults & kBusOff, 0U);
  event.kind = can::EventKind::kErrorPassive;
  event.state = can::BusState::kErrorPassive;
  r.master_bus().inject_event(event);
  r.rig.sim.step();
  EXPECT_NE(r.status().faults & kBusError, 0U);
  EXPECT_NE(r.status().text.find("CAN error passive"), std::string::npos);
  event.kind = can::EventKind::kNoAck;
  event.state = can::BusState::kErrorActive;
  r.master_bus().inject_event(event);
  r.rig.sim.step();
  EXPECT_EQ(r.status().faults & kBusError, 0U);  // an event, latched only
  r.rig.driver->fault_reset(r.rig.sim.now());
  EXPECT_EQ(r.status().latched_faults, 0U);
  event.kind = can::EventKind::kInterfaceDown;
  event.state = can::BusState::kDown;
  r.master_bus().inject_event(event);
  r.rig.sim.step();
  EXPECT_NE(r.status().faults & kBusOff, 0U);
  EXPECT_NE(r.status().text.find("CAN interface down"), std::string::npos) << r.status().text;
}

TEST(Driver, ReportsSendFailuresOncePerStreak) {
  ProbedRig r;
  ASSERT_TRUE(r.rig.bring_up());
  r.rig.control(0.1, 0.0);
  r.master_bus().fail_sends(can::Error{can::ErrorCode::kBufferFull, "transmit queue full"});
  r.rig.sim.run_for(100 * kMs);
  EXPECT_NE(r.status().faults & kSendFailed, 0U);
  EXPECT_GE(r.status().send_errors, 10U);
  EXPECT_NE(r.status().text.find("CAN send failed: transmit queue full"), std::string::npos)
      << r.status().text;
  r.master_bus().fail_sends(std::nullopt);
  r.rig.sim.run_for(100 * kMs);
  EXPECT_EQ(r.status().faults & kSendFailed, 0U);
}

TEST(Driver, RefusesNonFiniteCommandsAndStallsWithoutGoodOnes) {
  ProbedRig r;
  ASSERT_TRUE(r.rig.bring_up());
  r.rig.control(std::nan(""), 0.0);
  r.rig.sim.run_for(50 * kMs);
  EXPECT_NE(r.status().last_error.find("command refused"), std::string::npos);
  ASSERT_TRUE(
      r.rig.sim.run_until([&] { return (r.status().faults & kControlStalled) != 0; }, kSecond));
  EXPECT_EQ(r.status().goal, DriveGoal::kQuickStop);
}

// A command does not wait for the RPDO cycle: it goes out with the next update(), and the cycle
// goes on from there.
TEST(Driver, ACommandGoesOutWithTheNextUpdate) {
  ProbedRig r;
  ASSERT_TRUE(r.rig.bring_up());
  r.rig.control(0.2, 0.0);
  r.rig.sim.run_for(200 * kMs);
  r.rig.stop_control();
  // Just after an RPDO to the traction drive: the next one is a whole cycle away.
  const std::size_t before = r.probe.count(0x201);
  ASSERT_TRUE(r.rig.sim.run_until([&] { return r.probe.count(0x201) > before; }, kSecond));
  r.rig.sim.run_for(2 * kMs);
  const TimeNs at = r.rig.sim.now();
  r.rig.driver->command(0.5, 0.0, at);
  r.rig.sim.step();
  const auto sent = r.probe.with_id(0x201);
  ASSERT_FALSE(sent.empty());
  EXPECT_LE(sent.back().at, at + kMs);
  EXPECT_EQ(decode_rpdo1(sent.back().frame).value().target, 166667);  // 0.5 m/s in counts/s
  // Then every pdo_period again.
  r.probe.clear();
  r.rig.sim.run_for(100 * kMs);
  EXPECT_EQ(r.probe.count(0x201), 10U);
}

// What one update() sends leaves as one batch: the heartbeat rides with the RPDOs of the cycle
// before it falls due (one UDP datagram instead of three), early but never late, and the
// heartbeats stay a period apart.
TEST(Driver, TheHeartbeatAndTheRpdosOfACycleAreOneBatch) {
  ProbedRig r;
  ASSERT_TRUE(r.rig.bring_up());
  r.rig.control(0.2, 0.0);
  r.rig.sim.run_for(100 * kMs);
  r.master_bus().batches.clear();
  r.probe.clear();
  r.rig.sim.run_for(400 * kMs);

  const Cia402DriverOptions& o = r.rig.options.driver;
  const std::uint32_t heartbeat_id = 0x700 + o.master_node;
  std::size_t heartbeats_in_batches = 0;
  for (const auto& batch : r.master_bus().batches) {
    std::vector<std::uint32_t> ids;
    for (const can::CanFrame& f : batch) ids.push_back(f.id);
    // Both RPDOs in every batch, the heartbeat with them or not at all.
    EXPECT_EQ(std::count(ids.begin(), ids.end(), 0x201), 1) << batch.size();
    EXPECT_EQ(std::count(ids.begin(), ids.end(), 0x202), 1) << batch.size();
    heartbeats_in_batches +=
        static_cast<std::size_t>(std::count(ids.begin(), ids.end(), heartbeat_id));
  }
  const auto heartbeats = r.probe.with_id(heartbeat_id);
  EXPECT_EQ(heartbeats_in_batches, heartbeats.size());  // none went out on its own
  EXPECT_GE(heartbeats.size(), 19U);                    // 400 ms / 20 ms
  EXPECT_LE(heartbeats.size(), 21U);
  for (std::size_t i = 1; i < heartbeats.size(); ++i) {
    const TimeNs gap = heartbeats[i].at - heartbeats[i - 1].at;
    EXPECT_LE(gap, o.heartbeat_period) << "heartbeat " << i;
    EXPECT_GE(gap, o.heartbeat_period - o.pdo_period) << "heartbeat " << i;
  }
  // The drives saw every cycle: 40 RPDOs each.
  EXPECT_GE(r.probe.count(0x201), 39U);
  EXPECT_LE(r.probe.count(0x201), 41U);
}

TEST(Driver, QuickStopHoldsUntilEnable) {
  ProbedRig r;
  ASSERT_TRUE(r.rig.bring_up());
  r.rig.control(0.5, 0.2);
  r.rig.sim.run_for(kSecond);
  r.rig.driver->quick_stop(r.rig.sim.now());
  r.rig.sim.run_for(20 * kMs);
  EXPECT_EQ(r.rig.traction->state(), DriveState::kQuickStopActive);
  EXPECT_FALSE(r.status().ready);
  r.rig.sim.run_for(kSecond);
  EXPECT_EQ(r.rig.traction->state(), DriveState::kSwitchOnDisabled);  // option 2
  EXPECT_LT(std::abs(r.rig.traction->velocity()), 1e-6);
  EXPECT_EQ(r.status().faults, 0U);  // asked for: no fault
  r.rig.driver->enable(r.rig.sim.now());
  ASSERT_TRUE(r.rig.sim.run_until([&] { return r.status().ready; }, kSecond));
  r.rig.sim.run_for(kSecond);
  EXPECT_NEAR(r.rig.traction_speed(), 0.5, 1e-3);
}

TEST(Driver, StopIsOrderly) {
  ProbedRig r;
  ASSERT_TRUE(r.rig.bring_up());
  r.rig.driver->stop(r.rig.sim.now());
  r.rig.sim.settle();
  EXPECT_EQ(r.status().phase, DriverPhase::kIdle);
  EXPECT_EQ(r.rig.traction->state(), DriveState::kReadyToSwitchOn);
  EXPECT_EQ(r.rig.steering->state(), DriveState::kReadyToSwitchOn);
  EXPECT_EQ(r.rig.traction->nmt_state(), VirtualNmtState::kStopped);
  r.probe.clear();
  r.rig.sim.run_for(500 * kMs);
  EXPECT_EQ(r.probe.count(0x77F), 0U);                               // our heartbeat ended
  EXPECT_EQ(r.probe.count(0x081), 0U);                               // no EMCY from stopped drives
  EXPECT_EQ(r.rig.traction->state(), DriveState::kReadyToSwitchOn);  // power off: no reaction
  // And it starts again.
  r.rig.driver->start(r.rig.sim.now());
  ASSERT_TRUE(r.rig.sim.run_until([&] { return r.status().ready; }, kSecond));
}

TEST(Driver, AFaultResetThatDoesNotTakeIsReported) {
  ProbedRig r;
  ASSERT_TRUE(r.rig.bring_up());
  r.rig.control(0.2, 0.0);
  r.rig.traction->inject_fault(kEmcyEncoder, r.rig.sim.now(), true);
  r.rig.sim.run_for(200 * kMs);
  r.rig.driver->fault_reset(r.rig.sim.now());
  r.rig.sim.run_for(600 * kMs);
  EXPECT_NE(r.status().faults & kDriveFault, 0U);
  EXPECT_NE(r.status().last_error.find("traction drive (node 1): fault reset failed: still in "),
            std::string::npos)
      << r.status().last_error;
  // One reset edge per request: the drive was reset (and faulted again) once.
  EXPECT_EQ(r.rig.traction->counters().emcy, 2U);
  r.rig.traction->clear_fault_cause();
  r.rig.driver->fault_reset(r.rig.sim.now());
  ASSERT_TRUE(r.rig.sim.run_until([&] { return r.status().ready; }, kSecond)) << r.status().text;
}

class CountingNode final : public CanNode {
 public:
  void on_frame(const can::CanFrame& /*frame*/, TimeNs now) override {
    ++frames;
    last = now;
  }
  void on_event(const can::BusEvent& /*event*/, TimeNs /*now*/) override { ++events; }
  void update(TimeNs now) override {
    ++updates;
    last = now;
  }
  int frames = 0;
  int events = 0;
  int updates = 0;
  TimeNs last = 0;
};

TEST(Pump, HandsOverEverythingQueuedThenUpdates) {
  auto hub = std::make_shared<LoopbackHub>();
  auto a = LoopbackHub::open(hub);
  auto b = LoopbackHub::open(hub);
  for (int i = 0; i < 5; ++i) ASSERT_TRUE(a->send(frame(0x181, {1, 2, 3, 4, 5, 6})).ok());
  can::BusEvent event;
  b->inject_event(event);
  CountingNode node;
  TimeNs clock = 42;
  EXPECT_EQ(pump(*b, node, std::chrono::milliseconds(1), [&] { return clock++; }), 6U);
  EXPECT_EQ(node.frames, 5);
  EXPECT_EQ(node.events, 1);
  EXPECT_EQ(node.updates, 1);
  EXPECT_EQ(pump(*b, node, std::chrono::milliseconds(0), [&] { return clock; }), 0U);
  EXPECT_EQ(node.updates, 2);
  EXPECT_GT(system_now(), 1'600'000'000LL * 1'000'000'000LL);
  // pump_frames: the same hand-over, no update.
  for (int i = 0; i < 3; ++i) ASSERT_TRUE(a->send(frame(0x181, {1})).ok());
  EXPECT_EQ(pump_frames(*b, node, std::chrono::milliseconds(1), [&] { return clock; }), 3U);
  EXPECT_EQ(node.frames, 8);
  EXPECT_EQ(node.updates, 2);
}

// What the agent's loop order (pump_frames, command, update) relies on: an RPDO cycle that is
// due when the command comes goes out once, carrying the new command.
TEST(Driver, ACommandBeforeTheUpdateRidesTheDueCycle) {
  ProbedRig r;
  ASSERT_TRUE(r.rig.bring_up());
  r.rig.control(0.2, 0.0);
  r.rig.sim.run_for(100 * kMs);
  r.rig.stop_control();
  // Exactly when the next cycle is due: command, then update.
  const TimeNs due = r.rig.driver->next_due(r.rig.sim.now());
  r.rig.sim.run_for(due - r.rig.sim.now() - kMs);  // the harness updates the driver until then
  r.master_bus().batches.clear();
  r.rig.driver->command(0.5, 0.0, due);
  r.rig.driver->update(due);
  ASSERT_EQ(r.master_bus().batches.size(), 1U);
  bool carries_new_command = false;
  for (const can::CanFrame& f : r.master_bus().batches[0]) {
    if (f.id == 0x201) carries_new_command = decode_rpdo1(f).value().target == 166667;
  }
  EXPECT_TRUE(carries_new_command);
}

}  // namespace
}  // namespace react::canopen::test
