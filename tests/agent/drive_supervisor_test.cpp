// DriveSupervisor: what the CiA 402 driver reports makes the agent brake and say why. The
// driver and the two virtual drives are the real ones, on react_can's user-space UDP bus, in
// simulated time (tests/canopen's rig).

#include "react/agent/drive_supervisor.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "react/canopen/emcy.hpp"
#include "rig.hpp"

namespace react::agent {
namespace {

using canopen::DriverStatus;
using canopen::test::kMs;
using canopen::test::kSecond;
namespace driver_fault = canopen::driver_fault;

vehicle::AebDecision follow(double speed, double steering) {
  vehicle::AebDecision aeb;
  aeb.command.speed = speed;
  aeb.command.steering = steering;
  return aeb;
}

DriverStatus ready_driver() {
  DriverStatus status;
  status.ready = true;
  return status;
}

TEST(AgentFaults, EveryDriverFaultThatStopsTheRobotHasItsBit) {
  EXPECT_EQ(agent_faults(0), 0U);
  EXPECT_EQ(agent_faults(driver_fault::kDriveFault), kFaultDrive);
  EXPECT_EQ(agent_faults(driver_fault::kEmergency), kFaultDrive);
  EXPECT_EQ(agent_faults(driver_fault::kDriveDisabled), kFaultDrive);
  EXPECT_EQ(agent_faults(driver_fault::kBringUpFailed), kFaultDrive);
  EXPECT_EQ(agent_faults(driver_fault::kDriveReset), kFaultDrive);
  EXPECT_EQ(agent_faults(driver_fault::kHeartbeatLost), kFaultHeartbeatLost);
  EXPECT_EQ(agent_faults(driver_fault::kBusOff), kFaultCanBusOff);
  EXPECT_EQ(agent_faults(driver_fault::kSendFailed), kFaultCanBusOff);
  EXPECT_EQ(agent_faults(driver_fault::kControlStalled), kFaultControlOverrun);
  EXPECT_EQ(agent_faults(driver_fault::kBusError), 0U);  // CAN retransmits: not a fault
  EXPECT_EQ(agent_faults(driver_fault::kHeartbeatLost | driver_fault::kBusOff),
            kFaultHeartbeatLost | kFaultCanBusOff);
}

TEST(DriveSupervisor, ModesAndBraking) {
  DriveSupervisor supervisor;
  SupervisedCommand out = supervisor.update(follow(0.4, 0.1), ready_driver());
  EXPECT_EQ(out.mode, AgentMode::kFollowing);
  EXPECT_FALSE(out.braking);
  EXPECT_DOUBLE_EQ(out.speed, 0.4);
  EXPECT_DOUBLE_EQ(out.steering, 0.1);
  EXPECT_TRUE(out.detail.empty());

  out = supervisor.update(follow(0.4, 0.1), DriverStatus{});  // bring-up not finished
  EXPECT_EQ(out.mode, AgentMode::kStarting);
  EXPECT_EQ(out.speed, 0.0);

  vehicle::AebDecision aeb = follow(0.4, 0.1);
  aeb.braking = true;
  aeb.command.emergency_stop = true;
  out = supervisor.update(aeb, ready_driver());
  EXPECT_EQ(out.mode, AgentMode::kBraking);
  EXPECT_TRUE(out.braking);
  EXPECT_TRUE(out.aeb_active);
  EXPECT_EQ(out.speed, 0.0);
  EXPECT_DOUBLE_EQ(out.steering, 0.1);  // steering keeps its command

  DriverStatus faulted = ready_driver();
  faulted.faults = driver_fault::kHeartbeatLost;
  faulted.text = "traction: heartbeat lost";
  out = supervisor.update(follow(0.4, 0.1), faulted);
  EXPECT_EQ(out.mode, AgentMode::kFault);
  EXPECT_TRUE(out.braking);
  EXPECT_EQ(out.faults, kFaultHeartbeatLost);
  EXPECT_EQ(out.detail, "traction: heartbeat lost");

  const double nan = std::numeric_limits<double>::quiet_NaN();
  out = supervisor.update(follow(nan, nan), ready_driver());
  EXPECT_TRUE(out.braking);
  EXPECT_EQ(out.speed, 0.0);
  EXPECT_EQ(out.steering, 0.0);
}

// The 50 Hz loop: controller command -> supervisor -> driver, for `duration` of simulated time.
SupervisedCommand drive(canopen::test::Rig& rig, DriveSupervisor& supervisor,
                        const vehicle::AebDecision& aeb, TimeNs duration) {
  SupervisedCommand out;
  for (TimeNs t = 0; t < duration; t += 20 * kMs) {
    out = supervisor.update(aeb, rig.driver->status());
    rig.control(out.speed, out.steering);
    rig.sim.run_for(20 * kMs);
  }
  return out;
}

class DriveSupervisorOnTheBus : public ::testing::Test {
 protected:
  canopen::test::Rig rig{
      canopen::test::udp_factory(::testing::UnitTest::GetInstance()->current_test_info()->name())};
  DriveSupervisor supervisor;

  void SetUp() override {
    ASSERT_TRUE(rig.bring_up()) << rig.driver->status().last_error;
    const SupervisedCommand out = drive(rig, supervisor, follow(0.4, 0.1), kSecond);
    ASSERT_EQ(out.mode, AgentMode::kFollowing) << out.detail;
    ASSERT_NEAR(rig.traction_speed(), 0.4, 1e-3);
  }
};

TEST_F(DriveSupervisorOnTheBus, ADriveFaultBrakesAndIsReported) {
  rig.traction->inject_fault(canopen::kEmcyOverCurrent, rig.sim.now());
  const SupervisedCommand out = drive(rig, supervisor, follow(0.4, 0.1), kSecond);
  EXPECT_EQ(out.mode, AgentMode::kFault);
  EXPECT_TRUE((out.faults & kFaultDrive) != 0) << out.detail;
  EXPECT_TRUE(out.braking);
  EXPECT_EQ(out.speed, 0.0);
  EXPECT_FALSE(out.detail.empty());
  EXPECT_NEAR(rig.traction_speed(), 0.0, 1e-3);
}

TEST_F(DriveSupervisorOnTheBus, AFaultedTractionDriveBrakesOnItsQuickStopRamp) {
  const canopen::Cia402DriverOptions& options = rig.driver->options();
  EXPECT_EQ(braking_deceleration(rig.driver->status(), options), options.max_acceleration);
  rig.traction->inject_fault(canopen::kEmcyOverCurrent, rig.sim.now());
  // Its fault reaction from 0.4 m/s on the quick stop ramp, then fault.
  bool reacting = false;
  for (int step = 0; step < 50 && !reacting; ++step) {
    drive(rig, supervisor, follow(0.4, 0.1), 2 * kMs);
    reacting = rig.driver->status().traction.state == canopen::DriveState::kFaultReactionActive;
  }
  ASSERT_TRUE(reacting) << "the driver never saw the fault reaction";
  EXPECT_EQ(braking_deceleration(rig.driver->status(), options), options.quick_stop_deceleration);
  drive(rig, supervisor, follow(0.4, 0.1), kSecond);
  EXPECT_EQ(rig.driver->status().traction.state, canopen::DriveState::kFault);
  EXPECT_EQ(braking_deceleration(rig.driver->status(), options), options.max_acceleration);
}

TEST_F(DriveSupervisorOnTheBus, ALostHeartbeatBrakesAndIsReported) {
  rig.steering->power_off(rig.sim.now());  // the steering drive goes silent
  const SupervisedCommand out = drive(rig, supervisor, follow(0.4, 0.1), kSecond);
  EXPECT_EQ(out.mode, AgentMode::kFault);
  EXPECT_TRUE((out.faults & kFaultHeartbeatLost) != 0) << out.detail;
  EXPECT_EQ(out.speed, 0.0);
  EXPECT_NEAR(rig.traction_speed(), 0.0, 1e-3);  // the agent's speed 0 reached traction
}

TEST_F(DriveSupervisorOnTheBus, TheAebBrakesThroughTheDriverAndReleases) {
  vehicle::AebDecision aeb = follow(0.4, 0.1);
  aeb.braking = true;
  aeb.command.emergency_stop = true;
  SupervisedCommand out = drive(rig, supervisor, aeb, kSecond);
  EXPECT_EQ(out.mode, AgentMode::kBraking);
  EXPECT_NEAR(rig.traction_speed(), 0.0, 1e-3);
  out = drive(rig, supervisor, follow(0.4, 0.1), kSecond);
  EXPECT_EQ(out.mode, AgentMode::kFollowing);
  EXPECT_NEAR(rig.traction_speed(), 0.4, 1e-3);
}

}  // namespace
}  // namespace react::agent
