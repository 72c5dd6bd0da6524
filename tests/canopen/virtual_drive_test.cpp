// The virtual CiA 402 drive alone, driven frame by frame by the test over an in-memory bus: NMT,
// the SDO server, heartbeat producer and consumer, PDOs, the state machine, faults and EMCY.

#include "react/canopen/virtual_drive.hpp"

#include <gtest/gtest.h>

#include "loopback_bus.hpp"
#include "probe.hpp"
#include "react/canopen/emcy.hpp"
#include "react/canopen/nmt.hpp"
#include "react/canopen/objects.hpp"
#include "react/canopen/pdo.hpp"
#include "sim.hpp"

namespace react::canopen::test {
namespace {

can::CanFrame frame(std::uint32_t id, std::initializer_list<std::uint8_t> data) {
  return can::make_frame(id, data).value();
}

class VirtualDrive : public ::testing::Test {
 protected:
  void make(DriveKind kind, NodeId node = 1) {
    hub_ = std::make_shared<LoopbackHub>();
    test_bus_ = LoopbackHub::open(hub_);
    drive_bus_ = LoopbackHub::open(hub_);
    probe_ = std::make_unique<Probe>(*test_bus_);
    VirtualDriveOptions options;
    options.node = node;
    options.kind = kind;
    options.time_constant = 0.0;
    drive_ = std::make_unique<VirtualCia402Drive>(*drive_bus_, options);
    sim_.add(*test_bus_, {probe_.get()});
    sim_.add(*drive_bus_, {drive_.get()});
    drive_->power_on(sim_.now());
    sim_.run_for(20 * kMs);
  }

  // Sends `request` and returns the drive's response frame.
  can::CanFrame sdo(const SdoRequest& request) {
    probe_->clear();
    probe_->send(encode(request).value());
    sim_.settle();
    const auto responses = probe_->with_id(0x580 + request.node);
    EXPECT_EQ(responses.size(), 1U);
    return responses.empty() ? can::CanFrame{} : responses.back().frame;
  }
  // Reads an object; the abort code is returned in `abort` (0 on success).
  std::uint32_t read(ObjectAddress address, std::uint32_t& abort, NodeId node = 1) {
    auto response = decode_sdo_response(sdo(SdoRequest::upload(node, address)));
    EXPECT_TRUE(response.ok());
    abort = response->kind == SdoResponse::Kind::kAbort ? response->abort_code : 0;
    return response->data.as_unsigned();
  }
  std::uint32_t read(ObjectAddress address) {
    std::uint32_t abort = 0;
    const std::uint32_t value = read(address, abort);
    EXPECT_EQ(abort, 0U) << to_string(address);
    return value;
  }
  // Writes; returns the abort code (0 on success).
  std::uint32_t write(ObjectAddress address, SdoData data, NodeId node = 1) {
    auto response = decode_sdo_response(sdo(SdoRequest::download(node, address, data)));
    EXPECT_TRUE(response.ok());
    return response->kind == SdoResponse::Kind::kAbort ? response->abort_code : 0;
  }
  void nmt(NmtCommand command, NodeId node = 1) {
    NmtMessage message;
    message.command = command;
    message.node = node;
    probe_->send(encode(message).value());
    sim_.settle();
  }
  void rpdo(std::uint16_t controlword, std::int32_t target = 0) {
    Rpdo1 pdo;
    pdo.node = drive_->node();
    pdo.controlword = controlword;
    pdo.target = target;
    probe_->send(encode(pdo).value());
    sim_.settle();
  }
  Tpdo1 last_tpdo() { return decode_tpdo1(probe_->last(0x180 + drive_->node())).value(); }
  // Operational, in its mode, operation enabled.
  void enable() {
    ASSERT_EQ(write(od::kModesOfOperation, SdoData::i8(mode_of_operation(drive_->options().kind))),
              0U);
    nmt(NmtCommand::kStart);
    rpdo(0x06);
    rpdo(0x0F);
    ASSERT_EQ(drive_->state(), DriveState::kOperationEnabled);
  }

  SimHarness sim_;
  std::shared_ptr<LoopbackHub> hub_;
  std::unique_ptr<LoopbackBus> test_bus_;
  std::unique_ptr<LoopbackBus> drive_bus_;
  std::unique_ptr<Probe> probe_;
  std::unique_ptr<VirtualCia402Drive> drive_;
};

TEST_F(VirtualDrive, BootsIntoPreOperationalWithABootUpMessage) {
  make(DriveKind::kTraction);
  const auto boot = probe_->with_id(0x701);
  ASSERT_EQ(boot.size(), 1U);  // and no heartbeat: 0x1017 is 0 by default
  EXPECT_EQ(boot[0].frame, frame(0x701, {0x00}));
  EXPECT_EQ(boot[0].at - (sim_.now() - 20 * kMs), 10 * kMs);  // the boot time
  EXPECT_EQ(drive_->nmt_state(), VirtualNmtState::kPreOperational);
  EXPECT_EQ(drive_->state(), DriveState::kSwitchOnDisabled);
  EXPECT_EQ(drive_->statusword(), 0x0250);  // switch on disabled, voltage enabled, remote
  // Nothing but NMT and SDO in pre-operational: no TPDO, RPDOs ignored.
  rpdo(0x06);
  EXPECT_EQ(drive_->state(), DriveState::kSwitchOnDisabled);
  EXPECT_EQ(probe_->count(0x181), 0U);
}

TEST_F(VirtualDrive, NmtStartStopPreOperationalAndResets) {
  make(DriveKind::kTraction);
  nmt(NmtCommand::kStart, 2);  // another node
  EXPECT_EQ(drive_->nmt_state(), VirtualNmtState::kPreOperational);
  nmt(NmtCommand::kStart, 0);  // every node
  EXPECT_EQ(drive_->nmt_state(), VirtualNmtState::kOperational);
  EXPECT_EQ(last_tpdo().statusword, 0x0250);  // a TPDO on entering operational
  nmt(NmtCommand::kStop);
  EXPECT_EQ(drive_->nmt_state(), VirtualNmtState::kStopped);
  probe_->clear();
  probe_->send(encode(SdoRequest::upload(1, od::kStatusword)).value());
  sim_.settle();
  EXPECT_EQ(probe_->count(0x581), 0U);  // no SDO in stopped
  nmt(NmtCommand::kEnterPreOperational);
  EXPECT_EQ(drive_->nmt_state(), VirtualNmtState::kPreOperational);

  // Reset communication: communication parameters only.
  ASSERT_EQ(write(od::kProducerHeartbeatTime, SdoData::u16(500)), 0U);
  ASSERT_EQ(write(od::kProfileAcceleration, SdoData::u32(1234)), 0U);
  probe_->clear();
  nmt(NmtCommand::kResetCommunication);
  EXPECT_EQ(drive_->nmt_state(), VirtualNmtState::kInitialising);
  sim_.run_for(15 * kMs);
  EXPECT_EQ(probe_->with_id(0x701).at(0).frame, frame(0x701, {0x00}));
  EXPECT_EQ(read(od::kProducerHeartbeatTime), 0U);
  EXPECT_EQ(read(od::kProfileAcceleration), 1234U);
  // Reset node: everything.
  nmt(NmtCommand::kResetNode);
  sim_.run_for(15 * kMs);
  EXPECT_EQ(drive_->nmt_state(), VirtualNmtState::kPreOperational);
  EXPECT_EQ(read(od::kProfileAcceleration), drive_->options().defaults.profile_acceleration);
}

TEST_F(VirtualDrive, SdoServerReadsAndWritesTheObjectsTheDriverUses) {
  make(DriveKind::kTraction);
  EXPECT_EQ(read(od::kDeviceType), od::kDeviceTypeServo402);
  EXPECT_EQ(read(od::kRpdo1MappingCount), 2U);
  EXPECT_EQ(read(od::kRpdo1Mapping1), 0x60400010U);
  EXPECT_EQ(read(od::kRpdo1Mapping2), 0x60FF0020U);
  EXPECT_EQ(read(od::kTpdo1Mapping2), 0x606C0020U);
  EXPECT_EQ(read(od::kTpdo1Cob), 0x181U);
  EXPECT_EQ(read(od::kStatusword), 0x0250U);
  EXPECT_EQ(read(od::kModesOfOperationDisplay), 0U);
  EXPECT_EQ(write(od::kModesOfOperation, SdoData::i8(3)), 0U);
  EXPECT_EQ(read(od::kModesOfOperationDisplay), 3U);
  EXPECT_EQ(write(od::kQuickStopDeceleration, SdoData::u32(777777)), 0U);
  EXPECT_EQ(drive_->parameters().quick_stop_deceleration, 777777U);
  EXPECT_EQ(write(od::kConsumerHeartbeat1, SdoData::u32(0x007F0064)), 0U);
  EXPECT_EQ(read(od::kConsumerHeartbeat1), 0x007F0064U);
  EXPECT_EQ(write(od::kTargetVelocity, SdoData::i32(-5000)), 0U);
  EXPECT_EQ(static_cast<std::int32_t>(read(od::kTargetVelocity)), -5000);
  // The response's frame, byte for byte.
  EXPECT_EQ(sdo(SdoRequest::upload(1, od::kModesOfOperationDisplay)),
            frame(0x581, {0x4F, 0x61, 0x60, 0x00, 0x03, 0x00, 0x00, 0x00}));
}

TEST_F(VirtualDrive, SdoServerAbortsWhatItCannotServe) {
  make(DriveKind::kTraction);
  std::uint32_t abort = 0;
  read(ObjectAddress{0x2000, 0}, abort);
  EXPECT_EQ(abort, kAbortNoObject);
  read(od::kTargetPosition, abort);  // a profile position object: not on a traction drive
  EXPECT_EQ(abort, kAbortNoObject);
  read(ObjectAddress{0x1016, 2}, abort);
  EXPECT_EQ(abort, kAbortNoSubindex);
  EXPECT_EQ(write(od::kModesOfOperation, SdoData::u16(3)), kAbortLengthMismatch);
  EXPECT_EQ(write(od::kStatusword, SdoData::u16(0)), kAbortReadOnly);
  EXPECT_EQ(write(od::kModesOfOperation, SdoData::i8(1)), kAbortInvalidValue);  // pv only
  EXPECT_EQ(write(od::kQuickStopOption, SdoData::i16(3)), kAbortInvalidValue);
  EXPECT_EQ(write(od::kProfileAcceleration, SdoData::u32(0)), kAbortInvalidValue);
  EXPECT_EQ(write(od::kTpdo1TransmissionType, SdoData::u8(1)), kAbortInvalidValue);  // sync
  EXPECT_EQ(sdo(SdoRequest::upload(1, ObjectAddress{0x2000, 0})),
            frame(0x581, {0x80, 0x00, 0x20, 0x00, 0x00, 0x00, 0x02, 0x06}));
  // A segmented download is not served: abort 0x05040001 for its object.
  probe_->clear();
  probe_->send(0x601, {0x21, 0x00, 0x20, 0x00, 0x10, 0x00, 0x00, 0x00});
  sim_.settle();
  EXPECT_EQ(probe_->last(0x581), frame(0x581, {0x80, 0x00, 0x20, 0x00, 0x01, 0x00, 0x04, 0x05}));
  // Another node's SDO: not answered.
  probe_->clear();
  probe_->send(encode(SdoRequest::upload(9, od::kStatusword)).value());
  sim_.settle();
  EXPECT_TRUE(probe_->seen.empty());
  EXPECT_GE(drive_->counters().sdo_aborts, 10U);
}

TEST_F(VirtualDrive, HeartbeatProducer) {
  make(DriveKind::kTraction);
  ASSERT_EQ(write(od::kProducerHeartbeatTime, SdoData::u16(20)), 0U);
  probe_->clear();
  sim_.run_for(200 * kMs);
  const auto beats = probe_->with_id(0x701);
  ASSERT_EQ(beats.size(), 10U);
  for (const auto& beat : beats) EXPECT_EQ(beat.frame, frame(0x701, {0x7F}));
  for (std::size_t i = 1; i < beats.size(); ++i) EXPECT_EQ(beats[i].at - beats[i - 1].at, 20 * kMs);
  nmt(NmtCommand::kStart);
  sim_.run_for(20 * kMs);
  EXPECT_EQ(probe_->last(0x701), frame(0x701, {0x05}));
}

// What one update() has due (heartbeat, TPDO1) is one batch on the bus, or goes into the
// caller's batch (a robot's two drives share one) and not on the bus.
TEST_F(VirtualDrive, UpdateSendsWhatIsDueAsOneBatchOrIntoTheCallersBatch) {
  make(DriveKind::kTraction);
  ASSERT_EQ(write(od::kProducerHeartbeatTime, SdoData::u16(20)), 0U);
  ASSERT_EQ(write(od::kTpdo1EventTimer, SdoData::u16(10)), 0U);
  enable();
  sim_.run_for(100 * kMs);
  drive_bus_->batches.clear();
  probe_->clear();
  sim_.run_for(200 * kMs);
  std::size_t frames = 0;
  for (const auto& batch : drive_bus_->batches) frames += batch.size();
  EXPECT_EQ(frames, probe_->seen.size());  // everything it sent went in batches
  EXPECT_EQ(probe_->count(0x701), 10U);
  EXPECT_EQ(probe_->count(0x181), 20U);

  // Both due a long time on: both into the caller's batch, heartbeat first, none on the bus.
  drive_bus_->batches.clear();
  probe_->clear();
  can::FrameBatch out;
  drive_->update(sim_.now() + 100 * kMs, out);
  sim_.settle();
  ASSERT_EQ(out.size(), 2U);
  EXPECT_EQ(out[0].id, 0x701U);
  EXPECT_EQ(out[1].id, 0x181U);
  EXPECT_TRUE(drive_bus_->batches.empty());
  EXPECT_TRUE(probe_->seen.empty());
}

TEST_F(VirtualDrive, HeartbeatConsumerWatchesTheMasterOnceItHasHeardIt) {
  make(DriveKind::kTraction);
  ASSERT_EQ(write(od::kConsumerHeartbeat1, SdoData::u32(0x007F0032)), 0U);  // 0x7F, 50 ms
  sim_.run_for(200 * kMs);
  EXPECT_FALSE(drive_->master_heartbeat_lost());  // not armed before the first heartbeat
  enable();
  TimeNs last = 0;
  for (int i = 0; i < 10; ++i) {
    probe_->send(0x77F, {0x05});
    sim_.settle();
    last = sim_.now();
    sim_.run_for(20 * kMs);
  }
  EXPECT_FALSE(drive_->master_heartbeat_lost());
  probe_->clear();
  ASSERT_TRUE(sim_.run_until([&] { return drive_->master_heartbeat_lost(); }, kSecond));
  EXPECT_EQ(*drive_->master_heartbeat_lost_at() - last, 51 * kMs);  // > 50 ms, 1 ms steps
  EXPECT_EQ(drive_->counters().heartbeat_events, 1U);
  // Abort connection option 1 (default): fault, with EMCY 0x8130; pre-operational (0x1029).
  const auto emergency = decode_emergency(probe_->last(0x081)).value();
  EXPECT_EQ(emergency.error_code, kEmcyHeartbeat);
  EXPECT_EQ(emergency.error_register, kErrorRegisterGeneric | kErrorRegisterCommunication);
  EXPECT_EQ(drive_->nmt_state(), VirtualNmtState::kPreOperational);
  sim_.run_for(10 * kMs);
  EXPECT_EQ(drive_->state(), DriveState::kFault);
  EXPECT_EQ(read(od::kErrorCode), kEmcyHeartbeat);
  // The master is back: monitoring resumes; the fault stays until reset.
  probe_->send(0x77F, {0x05});
  sim_.settle();
  EXPECT_FALSE(drive_->master_heartbeat_lost());
  EXPECT_EQ(drive_->state(), DriveState::kFault);
}

TEST_F(VirtualDrive, AbortConnectionOptionsOtherThanFault) {
  make(DriveKind::kTraction);
  ASSERT_EQ(write(od::kConsumerHeartbeat1, SdoData::u32(0x007F0032)), 0U);
  ASSERT_EQ(write(od::kAbortConnectionOption, SdoData::i16(3)), 0U);  // quick stop
  ASSERT_EQ(write(ObjectAddress{0x1029, 1}, SdoData::u8(1)), 0U);     // NMT state unchanged
  enable();
  rpdo(0x0F, 100000);
  sim_.run_for(300 * kMs);
  probe_->send(0x77F, {0x05});
  sim_.settle();
  probe_->clear();
  ASSERT_TRUE(
      sim_.run_until([&] { return drive_->state() == DriveState::kQuickStopActive; }, kSecond));
  EXPECT_EQ(drive_->nmt_state(), VirtualNmtState::kOperational);
  EXPECT_EQ(decode_emergency(probe_->last(0x081)).value().error_code, kEmcyHeartbeat);
  ASSERT_TRUE(
      sim_.run_until([&] { return drive_->state() == DriveState::kSwitchOnDisabled; }, kSecond));
  EXPECT_EQ(drive_->velocity(), 0.0);
  // Back: the communication error is reset (EMCY 0x0000), no fault to reset.
  probe_->clear();
  probe_->send(0x77F, {0x05});
  sim_.settle();
  EXPECT_EQ(probe_->last(0x081), frame(0x081, {0, 0, 0, 0, 0, 0, 0, 0}));
  EXPECT_EQ(drive_->error_register(), 0);
}

TEST_F(VirtualDrive, ProfileVelocityFromRpdoToTpdo) {
  make(DriveKind::kTraction);
  ASSERT_EQ(write(od::kTpdo1EventTimer, SdoData::u16(10)), 0U);
  ASSERT_EQ(write(od::kModesOfOperation, SdoData::i8(3)), 0U);
  nmt(NmtCommand::kStart);
  rpdo(0x06);
  EXPECT_EQ(drive_->state(), DriveState::kReadyToSwitchOn);
  EXPECT_EQ(last_tpdo().statusword, 0x0231);  // sent on the change
  rpdo(0x07);
  EXPECT_EQ(last_tpdo().statusword, 0x0233);
  rpdo(0x0F, 50000);
  EXPECT_EQ(drive_->state(), DriveState::kOperationEnabled);
  sim_.run_for(2 * kSecond);  // 1e6 counts/s^2 by default: at speed within 50 ms
  EXPECT_NEAR(drive_->velocity(), 50000.0, 1e-6);
  const Tpdo1 pdo = last_tpdo();
  EXPECT_EQ(pdo.actual, 50000);
  // operation enabled, voltage enabled, remote, target reached
  EXPECT_EQ(pdo.statusword, 0x0637);
  // The event timer: a TPDO every 10 ms.
  probe_->clear();
  sim_.run_for(100 * kMs);
  EXPECT_EQ(probe_->count(0x181), 10U);
  // Above the max profile velocity: clamped, internal limit active.
  ASSERT_EQ(write(od::kMaxProfileVelocity, SdoData::u32(40000)), 0U);
  rpdo(0x0F, 50000);
  sim_.run_for(kSecond);
  EXPECT_NEAR(drive_->velocity(), 40000.0, 1e-6);
  EXPECT_NE(last_tpdo().statusword & statusword::kInternalLimitActive, 0);
  // Disable operation (0x07): back to switched on, the motor held at zero.
  rpdo(0x07);
  EXPECT_EQ(drive_->state(), DriveState::kSwitchedOn);
  sim_.run_for(kSecond);
  EXPECT_EQ(drive_->velocity(), 0.0);
  // A malformed RPDO is not applied.
  probe_->send(0x201, {0x0F, 0x00});
  sim_.settle();
  EXPECT_EQ(drive_->state(), DriveState::kSwitchedOn);
  EXPECT_EQ(drive_->counters().malformed, 1U);
}

TEST_F(VirtualDrive, ProfilePositionTakesSetPointsOnTheRisingEdge) {
  make(DriveKind::kSteering, 2);
  ASSERT_EQ(write(od::kProfileVelocity, SdoData::u32(10000), 2), 0U);
  ASSERT_EQ(write(od::kModesOfOperation, SdoData::i8(1), 2), 0U);
  nmt(NmtCommand::kStart, 2);
  rpdo(0x06);
  rpdo(0x0F);
  ASSERT_EQ(drive_->state(), DriveState::kOperationEnabled);
  rpdo(0x2F, 1500);  // a target without the edge: not taken
  sim_.run_for(100 * kMs);
  EXPECT_EQ(drive_->setpoint(), 0);
  EXPECT_EQ(drive_->position(), 0.0);
  rpdo(0x3F, 1500);  // bit 4 rises
  EXPECT_EQ(drive_->setpoint(), 1500);
  EXPECT_NE(last_tpdo().statusword & statusword::kSetPointAcknowledge, 0);
  rpdo(0x2F, 1500);  // bit 4 falls: acknowledge cleared
  EXPECT_EQ(last_tpdo().statusword & statusword::kSetPointAcknowledge, 0);
  sim_.run_for(kSecond);
  EXPECT_DOUBLE_EQ(drive_->position(), 1500.0);
  EXPECT_NE(drive_->statusword() & statusword::kTargetReached, 0);
  // Software position limits clamp the set-point.
  ASSERT_EQ(write(od::kSoftwarePositionLimitMin, SdoData::i32(-1000), 2), 0U);
  ASSERT_EQ(write(od::kSoftwarePositionLimitMax, SdoData::i32(1000), 2), 0U);
  rpdo(0x3F, -4000);
  EXPECT_EQ(drive_->setpoint(), -1000);
  EXPECT_NE(drive_->statusword() & statusword::kInternalLimitActive, 0);
  rpdo(0x2F, -4000);
  sim_.run_for(kSecond);
  EXPECT_DOUBLE_EQ(drive_->position(), -1000.0);
  EXPECT_EQ(last_tpdo().actual, -1000);
}

TEST_F(VirtualDrive, FaultEmcyAndFaultReset) {
  make(DriveKind::kTraction);
  enable();
  rpdo(0x0F, 100000);
  sim_.run_for(500 * kMs);
  probe_->clear();
  drive_->inject_fault(kEmcyOverCurrent, sim_.now());
  sim_.settle();
  EXPECT_EQ(probe_->last(0x081), frame(0x081, {0x10, 0x23, 0x03, 0, 0, 0, 0, 0}));
  EXPECT_EQ(drive_->state(), DriveState::kFaultReactionActive);
  EXPECT_EQ(last_tpdo().statusword & 0x4F, 0x0F);
  ASSERT_TRUE(sim_.run_until([&] { return drive_->state() == DriveState::kFault; }, kSecond));
  EXPECT_EQ(drive_->velocity(), 0.0);
  EXPECT_EQ(last_tpdo().statusword & 0x4F, 0x08);
  EXPECT_EQ(read(od::kErrorRegister), 0x03U);
  // Enable operation does nothing in fault; the rising edge of bit 7 resets.
  rpdo(0x0F);
  EXPECT_EQ(drive_->state(), DriveState::kFault);
  probe_->clear();
  rpdo(0x80);
  EXPECT_EQ(drive_->state(), DriveState::kSwitchOnDisabled);
  EXPECT_EQ(probe_->last(0x081), frame(0x081, {0, 0, 0, 0, 0, 0, 0, 0}));  // error reset
  EXPECT_EQ(drive_->error_code(), 0);
  rpdo(0x06);
  rpdo(0x0F);
  EXPECT_EQ(drive_->state(), DriveState::kOperationEnabled);

  // A fault whose cause persists: a reset faults it again.
  drive_->inject_fault(kEmcyMotorTemperature, sim_.now(), true);
  sim_.run_for(100 * kMs);
  rpdo(0x00);
  probe_->clear();
  rpdo(0x80);
  EXPECT_NE(drive_->state(), DriveState::kSwitchOnDisabled);
  EXPECT_EQ(decode_emergency(probe_->last(0x081)).value().error_code, kEmcyMotorTemperature);
  drive_->clear_fault_cause();
  sim_.run_for(100 * kMs);
  rpdo(0x00);
  rpdo(0x80);
  EXPECT_EQ(drive_->state(), DriveState::kSwitchOnDisabled);
}

TEST_F(VirtualDrive, QuickStopOptionCodes) {
  make(DriveKind::kTraction);
  enable();
  // Option 6: quick stop ramp, then stay in quick stop active; enable operation returns (16).
  ASSERT_EQ(write(od::kQuickStopOption, SdoData::i16(6)), 0U);
  rpdo(0x0F, 100000);
  sim_.run_for(500 * kMs);
  rpdo(0x02);
  EXPECT_EQ(drive_->state(), DriveState::kQuickStopActive);
  EXPECT_EQ(drive_->statusword() & statusword::kQuickStop, 0);
  sim_.run_for(500 * kMs);
  EXPECT_EQ(drive_->state(), DriveState::kQuickStopActive);
  EXPECT_EQ(drive_->velocity(), 0.0);
  rpdo(0x0F, 100000);
  EXPECT_EQ(drive_->state(), DriveState::kOperationEnabled);
  // Option 0: power off at once, then switch on disabled.
  ASSERT_EQ(write(od::kQuickStopOption, SdoData::i16(0)), 0U);
  sim_.run_for(500 * kMs);
  rpdo(0x02);
  sim_.step();
  EXPECT_EQ(drive_->state(), DriveState::kSwitchOnDisabled);
}

TEST_F(VirtualDrive, BusOffEndsTheConnection) {
  make(DriveKind::kTraction);
  enable();
  can::BusEvent off;
  off.kind = can::EventKind::kBusOff;
  off.state = can::BusState::kBusOff;
  drive_bus_->inject_event(off);
  probe_->clear();
  sim_.step();
  EXPECT_EQ(drive_->state(), DriveState::kFaultReactionActive);  // option 1: fault
  EXPECT_EQ(probe_->count(0x081), 0U);                           // nothing goes out bus-off
  can::BusEvent restarted;
  restarted.kind = can::EventKind::kRestarted;
  restarted.state = can::BusState::kErrorActive;
  drive_bus_->inject_event(restarted);
  sim_.step();
  EXPECT_EQ(decode_emergency(probe_->last(0x081)).value().error_code, kEmcyBusOffRecovered);
}

TEST_F(VirtualDrive, PowerOffIsSilent) {
  make(DriveKind::kTraction);
  ASSERT_EQ(write(od::kProducerHeartbeatTime, SdoData::u16(10)), 0U);
  drive_->power_off(sim_.now());
  probe_->clear();
  sim_.run_for(100 * kMs);
  probe_->send(encode(SdoRequest::upload(1, od::kStatusword)).value());
  sim_.settle();
  EXPECT_TRUE(probe_->seen.empty());
  EXPECT_EQ(drive_->nmt_state(), VirtualNmtState::kOff);
}

TEST(VirtualDriveOptions, AreValidated) {
  VirtualDriveOptions options;
  EXPECT_TRUE(validate(options).ok());
  options.node = 0;
  EXPECT_EQ(validate(options).error().message, "virtual drive: node 0 outside 1..127");
  options.node = 1;
  options.defaults.quick_stop_option = 3;
  EXPECT_FALSE(validate(options).ok());
  auto hub = std::make_shared<LoopbackHub>();
  auto bus = LoopbackHub::open(hub);
  EXPECT_THROW(VirtualCia402Drive(*bus, options), std::invalid_argument);
}

}  // namespace
}  // namespace react::canopen::test
