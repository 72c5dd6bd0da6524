// Controller: the 50 Hz step (tracking, AEB, drive supervision) in closed loop with the bicycle
// model, in simulated time.

#include "react/agent/controller.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "react/vehicle/bicycle_model.hpp"

namespace react::agent {
namespace {

constexpr TimeNs kPeriod = 20'000'000;  // 50 Hz
constexpr double kSpeed = 0.5;

// Straight along +x from the origin at kSpeed, for 20 s.
PlannedTrajectory straight_ahead() {
  PlannedTrajectory t;
  t.robot_id = 1;
  QuinticPiece piece;
  piece.duration = 20.0;
  piece.coefficients.col(1) = Eigen::Vector2d(kSpeed, 0.0);
  t.pieces = {piece};
  return t;
}

struct ClosedLoop {
  vehicle::VehicleState state;
  ControlOutput last;
  double max_lateral_error = 0.0;
  int braking_cycles = 0;
};

ClosedLoop run(Controller& controller, const ControlInputs& base, double seconds) {
  const vehicle::VehicleOptions vehicle;
  auto model = vehicle::BicycleModel::create(vehicle);
  EXPECT_TRUE(model.ok());
  ClosedLoop out;
  out.state.speed = kSpeed;  // already rolling with the reference
  for (TimeNs now = 0; now < static_cast<TimeNs>(seconds * 1e9); now += kPeriod) {
    ControlInputs inputs = base;
    inputs.now = now;
    inputs.state = out.state;
    out.last = controller.step(inputs);
    if (out.last.command.braking) ++out.braking_cycles;
    out.max_lateral_error = std::max(out.max_lateral_error, std::abs(out.state.pose.position.y()));
    vehicle::VehicleCommand command;
    command.speed = out.last.command.speed;
    command.steering = out.last.command.steering;
    command.emergency_stop = out.last.aeb.command.emergency_stop;
    auto next = model->step(out.state, command, 0.02);
    EXPECT_TRUE(next.ok());
    out.state = *next;
  }
  return out;
}

Controller make_controller() {
  auto controller = Controller::create(vehicle::VehicleOptions{});
  EXPECT_TRUE(controller.ok()) << controller.error().message;
  return std::move(controller).value();
}

TEST(Controller, FollowsTheTrajectoryOnAFreeRoad) {
  Controller controller = make_controller();
  const PlannedTrajectory trajectory = straight_ahead();
  ControlInputs inputs;
  inputs.trajectory = &trajectory;
  const ClosedLoop r = run(controller, inputs, 4.0);
  EXPECT_EQ(r.last.command.mode, AgentMode::kFollowing);
  EXPECT_EQ(r.braking_cycles, 0);
  EXPECT_NEAR(r.state.pose.position.x(), kSpeed * 4.0, 0.02);
  EXPECT_LT(r.max_lateral_error, 1e-3);
  EXPECT_NEAR(r.state.speed, kSpeed, 0.01);
}

TEST(Controller, TheAebStopsBeforeAWallThePlanDrivesInto) {
  Controller controller = make_controller();
  const PlannedTrajectory trajectory = straight_ahead();
  std::vector<Eigen::Vector2d> wall;  // across the path at x = 1.5
  for (double y = -0.3; y <= 0.3; y += 0.02) wall.emplace_back(1.5, y);
  ControlInputs inputs;
  inputs.trajectory = &trajectory;
  inputs.scan_points = wall;
  const ClosedLoop r = run(controller, inputs, 6.0);
  EXPECT_EQ(r.last.command.mode, AgentMode::kBraking);
  EXPECT_TRUE(r.last.command.aeb_active);
  EXPECT_GT(r.braking_cycles, 0);
  EXPECT_NEAR(r.state.speed, 0.0, 1e-9);
  // The body (0.22 m long, rear axle 0.035 m from its back) stops short of the wall.
  const double front = r.state.pose.position.x() + 0.22 - 0.035;
  EXPECT_LT(front, 1.5);
  EXPECT_GT(front, 1.2);  // and not absurdly early
  // The status names what it braked for: a point of the wall straight ahead.
  const std::string detail = describe_aeb(r.last.aeb, inputs);
  EXPECT_EQ(detail.rfind("AEB: ", 0), 0U) << detail;
  EXPECT_TRUE(detail == "AEB: holding, no threat within the horizon" ||
              detail.rfind("AEB: scan point at (1.50, ", 0) == 0)
      << detail;
}

TEST(Controller, TheAebDescriptionNamesTheThreat) {
  ControlInputs inputs;
  std::vector<RobotState> robots(2);
  robots[1].robot_id = 7;
  inputs.robots = robots;
  const std::vector<Eigen::Vector2d> points = {{1.0, 2.0}, {8.414, 3.716}};
  inputs.scan_points = points;
  TrackedObstacle obstacle;
  obstacle.id = 4;
  obstacle.position = Eigen::Vector2d(4.1, 1.0);
  const std::vector<TrackedObstacle> obstacles = {obstacle};
  inputs.obstacles = obstacles;

  vehicle::AebDecision aeb;
  EXPECT_EQ(describe_aeb(aeb, inputs), "");  // not braking
  aeb.braking = true;
  aeb.ttc.ttc = 0.4249;
  aeb.ttc.kind = vehicle::ThreatKind::kRobot;
  aeb.ttc.index = 1;
  EXPECT_EQ(describe_aeb(aeb, inputs), "AEB: robot 7, TTC 0.42 s");
  aeb.ttc.kind = vehicle::ThreatKind::kScanPoint;
  EXPECT_EQ(describe_aeb(aeb, inputs), "AEB: scan point at (8.41, 3.72), TTC 0.42 s");
  aeb.ttc.kind = vehicle::ThreatKind::kObstacle;
  aeb.ttc.index = 0;
  EXPECT_EQ(describe_aeb(aeb, inputs), "AEB: obstacle 4 at (4.10, 1.00), TTC 0.42 s");
  aeb.ttc.index = 5;  // not in the inputs: the kind alone
  EXPECT_EQ(describe_aeb(aeb, inputs), "AEB: obstacle, TTC 0.42 s");
  aeb.ttc = vehicle::TimeToCollision{};
  EXPECT_EQ(describe_aeb(aeb, inputs), "AEB: holding, no threat within the horizon");
}

TEST(Controller, WithoutATrajectoryItStops) {
  Controller controller = make_controller();
  const ClosedLoop r = run(controller, ControlInputs{}, 2.0);
  EXPECT_EQ(r.last.command.mode, AgentMode::kIdle);
  EXPECT_NEAR(r.state.speed, 0.0, 1e-6);  // speed 0 through the drive's lag
}

TEST(Controller, AFaultedDriveBrakesAndIsTheMode) {
  Controller controller = make_controller();
  const PlannedTrajectory trajectory = straight_ahead();
  canopen::DriverStatus driver;
  driver.ready = false;
  driver.faults = canopen::driver_fault::kBusOff;
  driver.text = "bus-off";
  ControlInputs inputs;
  inputs.trajectory = &trajectory;
  inputs.driver = &driver;
  const ClosedLoop r = run(controller, inputs, 2.0);
  EXPECT_EQ(r.last.command.mode, AgentMode::kFault);
  EXPECT_EQ(r.last.command.faults, kFaultCanBusOff);
  EXPECT_EQ(r.last.command.detail, "bus-off");
  EXPECT_NEAR(r.state.speed, 0.0, 1e-6);
}

}  // namespace
}  // namespace react::agent
