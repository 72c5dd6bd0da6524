#include "scenarios.hpp"

#include <cmath>
#include <cstdio>

#include "react/canopen/emcy.hpp"

namespace react::canopen::test::scenario {
namespace {

using namespace driver_fault;

double ms(TimeNs ns) { return static_cast<double>(ns) / 1e6; }

void print_measured(const char* what, double value, const char* unit, const can::CanBus& bus) {
  const std::string transport =
      bus.interface() == "loopback" ? "loopback" : std::string(can::to_string(bus.kind()));
  std::printf("[measured] %s: %.1f %s (%s bus %s)\n", what, value, unit, transport.c_str(),
              bus.interface().c_str());
}

// Brings the rig up, commanding (speed, steering), and lets it settle for `settle` seconds.
void run_at(Rig& rig, double speed, double steering, TimeNs settle = kSecond) {
  ASSERT_TRUE(rig.bring_up()) << rig.driver->status().last_error;
  rig.control(speed, steering);
  rig.sim.run_for(settle);
  ASSERT_EQ(rig.driver->status().faults, 0U) << rig.driver->status().text;
}

}  // namespace

void bring_up_to_operation_enabled(const BusFactory& make) {
  Rig rig(make);
  const TimeNs start = rig.sim.now();
  ASSERT_TRUE(rig.bring_up()) << rig.driver->status().last_error;
  print_measured("bring-up to operation enabled", ms(rig.sim.now() - start), "ms simulated",
                 *rig.master_bus);

  const DriverStatus& status = rig.driver->status();
  EXPECT_EQ(status.phase, DriverPhase::kRunning);
  EXPECT_EQ(status.goal, DriveGoal::kOperationEnabled);
  EXPECT_TRUE(status.ready);
  EXPECT_EQ(status.faults, 0U) << status.text;
  EXPECT_EQ(status.bringups, 1U);
  EXPECT_EQ(status.traction.state, DriveState::kOperationEnabled);
  EXPECT_EQ(status.steering.state, DriveState::kOperationEnabled);
  EXPECT_EQ(status.traction.nmt, NmtState::kOperational);

  for (const VirtualCia402Drive* drive : {rig.traction.get(), rig.steering.get()}) {
    EXPECT_EQ(drive->nmt_state(), VirtualNmtState::kOperational);
    EXPECT_EQ(drive->state(), DriveState::kOperationEnabled);
    const VirtualDriveParameters& p = drive->parameters();
    EXPECT_EQ(p.producer_heartbeat_ms, 20);
    EXPECT_EQ(p.consumer_heartbeat, 127U << 16 | 60U);  // our node id, our heartbeat timeout
    EXPECT_EQ(p.tpdo1_event_timer_ms, 10);              // our pdo_period
    EXPECT_EQ(p.abort_connection_option, 1);
  }
  // Traction: 333333.3 counts per metre (gear 10, 1000 counts/rad, wheel radius 0.03 m).
  const VirtualDriveParameters& t = rig.traction->parameters();
  EXPECT_EQ(t.mode_of_operation, 3);
  EXPECT_EQ(t.max_profile_velocity, 333333U);  // 1 m/s
  EXPECT_EQ(t.profile_acceleration, 666667U);  // 2 m/s^2
  EXPECT_EQ(t.profile_deceleration, 666667U);
  EXPECT_EQ(t.quick_stop_deceleration, 2000000U);  // 6 m/s^2
  // Steering: 10000 counts/rad.
  const VirtualDriveParameters& s = rig.steering->parameters();
  EXPECT_EQ(s.mode_of_operation, 1);
  EXPECT_EQ(s.profile_velocity, 30000U);       // 3 rad/s
  EXPECT_EQ(s.profile_acceleration, 300000U);  // 30 rad/s^2
  EXPECT_EQ(s.position_limit_min, -5000);      // -0.5 rad
  EXPECT_EQ(s.position_limit_max, 5000);
  // The frames went over the bus (each side received what the other sent).
  EXPECT_GT(rig.master_bus->stats().frames_sent, 20U);
  EXPECT_EQ(rig.drive_bus->stats().frames_received, rig.master_bus->stats().frames_sent);
  EXPECT_EQ(rig.master_bus->stats().frames_received, rig.drive_bus->stats().frames_sent);
  // Nothing moves without a command: zero speed, the steering held where it is.
  rig.sim.run_for(100 * kMs);
  EXPECT_EQ(rig.traction->velocity(), 0.0);
  EXPECT_EQ(rig.steering->position(), 0.0);
}

void commands_reach_the_drives_and_feedback_comes_back(const BusFactory& make) {
  Rig rig(make);
  run_at(rig, 0.5, 0.3);
  EXPECT_EQ(rig.traction->setpoint(), 166667);  // 0.5 m/s in counts/s
  EXPECT_EQ(rig.steering->setpoint(), 3000);    // 0.3 rad in counts
  EXPECT_NEAR(rig.traction->velocity(), 166667.0, 200.0);
  EXPECT_NEAR(rig.steering->position(), 3000.0, 20.0);
  const DriverStatus& status = rig.driver->status();
  EXPECT_NEAR(status.speed, 0.5, 1e-3);
  EXPECT_NEAR(status.steering_angle, 0.3, 2e-3);
  // The TPDO event timer.
  EXPECT_LE(rig.sim.now() - status.feedback_stamp, rig.driver->options().pdo_period);
  EXPECT_TRUE(status.ready);

  // Backwards and the other way.
  rig.control(-0.2, -0.1);
  rig.sim.run_for(kSecond);
  EXPECT_EQ(rig.traction->setpoint(), -66667);
  EXPECT_EQ(rig.steering->setpoint(), -1000);
  EXPECT_NEAR(status.speed, -0.2, 1e-3);
  EXPECT_NEAR(status.steering_angle, -0.1, 2e-3);
  EXPECT_NEAR(rig.traction_speed(), -0.2, 1e-3);
  EXPECT_NEAR(rig.steering_angle(), -0.1, 2e-3);

  // Beyond the limits: clamped to 1 m/s and 0.5 rad.
  rig.control(5.0, 2.0);
  rig.sim.run_for(kSecond);
  EXPECT_EQ(rig.traction->setpoint(), 333333);
  EXPECT_EQ(rig.steering->setpoint(), 5000);
  EXPECT_NEAR(status.speed, 1.0, 2e-3);
  EXPECT_NEAR(status.steering_angle, 0.5, 2e-3);
  EXPECT_EQ(status.faults, 0U) << status.text;
}

void heartbeat_loss_stops_the_drives(const BusFactory& make) {
  Rig rig(make);
  run_at(rig, 0.5, 0.2);
  ASSERT_NEAR(rig.traction_speed(), 0.5, 1e-3);

  // The agent's process stalls: no heartbeat, no PDO, nothing.
  rig.sim.endpoint(rig.master).frozen = true;
  const TimeNs frozen_at = rig.sim.now();
  const auto stopped = [&] {
    return rig.traction->master_heartbeat_lost() && rig.steering->master_heartbeat_lost() &&
           std::abs(rig.traction_speed()) < 0.005 && rig.steering->motor().at_rest(20.0);
  };
  ASSERT_TRUE(rig.sim.run_until(stopped, kSecond));
  const TimeNs stop_time = rig.sim.now() - frozen_at;
  const TimeNs detected = *rig.traction->master_heartbeat_lost_at() - frozen_at;
  print_measured("heartbeat loss: the drives detected it after", ms(detected), "ms simulated",
                 *rig.master_bus);
  print_measured("heartbeat loss: traction at rest (< 1% of 0.5 m/s) after", ms(stop_time),
                 "ms simulated", *rig.master_bus);
  EXPECT_LE(detected, 61 * kMs);  // timeout 60 ms after the last heartbeat, 1 ms steps
  EXPECT_LE(stop_time, 200 * kMs);
  // Abort connection option 1: quick stop ramp, then Fault, with EMCY 0x8130; and the
  // communication error behaviour took them to pre-operational.
  for (VirtualCia402Drive* drive : {rig.traction.get(), rig.steering.get()}) {
    rig.sim.run_until([&] { return drive->state() == DriveState::kFault; }, 100 * kMs);
    EXPECT_EQ(drive->state(), DriveState::kFault);
    EXPECT_EQ(drive->error_code(), kEmcyHeartbeat);
    EXPECT_EQ(drive->nmt_state(), VirtualNmtState::kPreOperational);
  }

  // The agent comes back: the driver restarts NMT, sees the faults, resets them, runs again.
  rig.sim.endpoint(rig.master).frozen = false;
  ASSERT_TRUE(rig.sim.run_until(
      [&] {
        const DriverStatus& s = rig.driver->status();
        return s.traction.state == DriveState::kFault && s.steering.state == DriveState::kFault;
      },
      kSecond));
  const DriverStatus& status = rig.driver->status();
  EXPECT_NE(status.faults & kDriveFault, 0U);
  EXPECT_NE(status.latched_faults & kEmergency, 0U);
  EXPECT_NE(status.text.find("fault"), std::string::npos) << status.text;
  rig.driver->fault_reset(rig.sim.now());
  ASSERT_TRUE(rig.sim.run_until([&] { return rig.driver->status().ready; }, kSecond))
      << rig.driver->status().text;
  rig.sim.run_for(kSecond);
  EXPECT_NEAR(rig.traction_speed(), 0.5, 1e-3);
  EXPECT_EQ(rig.driver->status().faults, 0U) << rig.driver->status().text;
}

void fault_then_fault_reset_then_enabled(const BusFactory& make) {
  Rig rig(make);
  run_at(rig, 0.3, 0.1);
  rig.traction->inject_fault(kEmcyOverCurrent, rig.sim.now());
  rig.sim.settle();
  ASSERT_TRUE(
      rig.sim.run_until([&] { return (rig.driver->status().faults & kDriveFault) != 0; }, kSecond));
  const DriverStatus& status = rig.driver->status();
  EXPECT_TRUE((status.traction.state == DriveState::kFaultReactionActive) ||
              (status.traction.state == DriveState::kFault));
  EXPECT_FALSE(status.ready);
  EXPECT_NE(status.faults & kEmergency, 0U);
  EXPECT_NE(status.text.find("traction drive (node 1)"), std::string::npos) << status.text;
  EXPECT_NE(status.text.find("0x2310"), std::string::npos) << status.text;
  // The traction stops on its quick stop ramp and stays in Fault; the driver leaves the
  // steering alone (braking is the agent's decision).
  ASSERT_TRUE(
      rig.sim.run_until([&] { return rig.traction->state() == DriveState::kFault; }, kSecond));
  rig.sim.run_for(200 * kMs);
  EXPECT_EQ(rig.traction->state(), DriveState::kFault);
  EXPECT_LT(std::abs(rig.traction_speed()), 0.005);
  EXPECT_EQ(rig.steering->state(), DriveState::kOperationEnabled);

  const TimeNs reset_at = rig.sim.now();
  rig.driver->fault_reset(rig.sim.now());
  ASSERT_TRUE(rig.sim.run_until([&] { return rig.driver->status().ready; }, kSecond))
      << rig.driver->status().text;
  print_measured("fault reset to operation enabled", ms(rig.sim.now() - reset_at), "ms simulated",
                 *rig.master_bus);
  EXPECT_EQ(rig.traction->state(), DriveState::kOperationEnabled);
  EXPECT_EQ(rig.traction->error_code(), 0);
  EXPECT_FALSE(status.traction.emcy_active);  // EMCY 0x0000 arrived
  EXPECT_EQ(status.traction.emcy_code, kEmcyNoError);
  EXPECT_EQ(status.faults, 0U) << status.text;
  EXPECT_EQ(status.latched_faults, 0U);
  rig.sim.run_for(kSecond);
  EXPECT_NEAR(rig.traction_speed(), 0.3, 1e-3);
}

void emcy_is_reported(const BusFactory& make) {
  Rig rig(make);
  run_at(rig, 0.2, 0.0);
  rig.steering->inject_fault(kEmcyDriveTemperature, rig.sim.now());
  rig.sim.settle();
  const DriverStatus& status = rig.driver->status();
  EXPECT_NE(status.faults & kEmergency, 0U);
  EXPECT_TRUE(status.steering.emcy_active);
  EXPECT_EQ(status.steering.emcy_code, kEmcyDriveTemperature);
  EXPECT_EQ(status.steering.error_register, kErrorRegisterGeneric | kErrorRegisterTemperature);
  EXPECT_EQ(status.steering.emcy_count, 1U);
  EXPECT_FALSE(status.traction.emcy_active);
  EXPECT_NE(status.text.find("steering drive (node 2): EMCY 0x4310 (excess drive temperature), "
                             "error register 0x09"),
            std::string::npos)
      << status.text;
  EXPECT_NE(status.last_error.find("EMCY 0x4310"), std::string::npos) << status.last_error;
  // Reported, not acted on: it is the agent that brakes.
  EXPECT_EQ(status.goal, DriveGoal::kOperationEnabled);
  rig.driver->fault_reset(rig.sim.now());
  ASSERT_TRUE(rig.sim.run_until([&] { return rig.driver->status().ready; }, kSecond));
  EXPECT_FALSE(status.steering.emcy_active);
  EXPECT_EQ(status.steering.emcy_count, 2U);  // and the 0x0000 after the reset
}

void control_loop_stall_quick_stops(const BusFactory& make) {
  Rig rig(make);
  run_at(rig, 0.5, 0.2);
  rig.stop_control();
  const TimeNs last = rig.last_command();
  ASSERT_TRUE(rig.sim.run_until(
      [&] { return rig.traction->state() != DriveState::kOperationEnabled; }, kSecond));
  const TimeNs reaction = rig.sim.now() - last;
  EXPECT_EQ(rig.traction->state(), DriveState::kQuickStopActive);
  EXPECT_EQ(rig.steering->state(), DriveState::kQuickStopActive);
  // command_timeout (100 ms), then at most one RPDO period (10 ms) and a 1 ms step.
  const Cia402DriverOptions& o = rig.driver->options();
  EXPECT_GT(reaction, o.command_timeout);
  EXPECT_LE(reaction, o.command_timeout + o.pdo_period + kMs);
  const DriverStatus& status = rig.driver->status();
  EXPECT_NE(status.faults & kControlStalled, 0U);
  EXPECT_EQ(status.goal, DriveGoal::kQuickStop);
  EXPECT_NE(status.text.find("control loop stalled"), std::string::npos) << status.text;
  // Quick stop option 2: quick stop ramp (6 m/s^2), then switch on disabled.
  ASSERT_TRUE(rig.sim.run_until(
      [&] { return rig.traction->state() == DriveState::kSwitchOnDisabled; }, kSecond));
  print_measured("control-loop stall: quick stop at the drive after the last command", ms(reaction),
                 "ms simulated", *rig.master_bus);
  print_measured("control-loop stall: traction stopped after the last command",
                 ms(rig.sim.now() - last), "ms simulated", *rig.master_bus);
  EXPECT_LT(std::abs(rig.traction_speed()), 1e-3);
  rig.sim.run_for(200 * kMs);
  EXPECT_EQ(rig.traction->state(), DriveState::kSwitchOnDisabled);  // held there

  // The loop is back: enable() re-arms.
  rig.control(0.4, 0.0);
  rig.driver->enable(rig.sim.now());
  ASSERT_TRUE(rig.sim.run_until([&] { return rig.driver->status().ready; }, kSecond));
  rig.sim.run_for(kSecond);
  EXPECT_NEAR(rig.traction_speed(), 0.4, 1e-3);
  EXPECT_EQ(rig.driver->status().faults, 0U) << rig.driver->status().text;
}

}  // namespace react::canopen::test::scenario
