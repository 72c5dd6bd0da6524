// AgentNode over real Fast DDS and the UDP CAN bus: what the running agent tells the others
// while it cannot drive its plans.

#include "react/agent/agent_node.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <optional>
#include <string>
#include <thread>

#include "child_process.hpp"
#include "react/canopen/node.hpp"
#include "react/dds/publisher.hpp"
#include "react/dds/subscriber.hpp"
#include "react/dds/topics.hpp"
#include "samples.hpp"

namespace react::agent {
namespace {

// Robot 1 drives along +x at 0.3 m/s in its slot, but no drive answers on its bus: the agent
// stays in mode starting (its drives are not up) and the robot would stand. An optimised plan
// with its slot would tell the others that it drives on at 0.3 m/s; what it publishes instead is
// a stop from its state.
TEST(AgentNode, WhileItsDrivesAreNotUpTheAgentPublishesAStopFromItsState) {
  dds::ParticipantOptions participant_options;
  participant_options.domain_id = test::test_domain_id();
  dds::Participant participant(participant_options);

  AgentNodeOptions options;
  options.robot_id = 1;
  options.bus.kind = can::BusKind::kUdp;
  options.bus.interface = "react-agent-node-test-" + std::to_string(::getpid());
  dds::Publisher<dds::FormationTopic> formation_pub(participant);
  dds::Publisher<dds::RobotStateTopic> state_pub(participant);
  dds::Subscriber<dds::TrajectoryTopic> trajectory_sub(participant);
  dds::Subscriber<dds::AgentStatusTopic> status_sub(participant);
  AgentNode node(participant, options);
  node.start();
  // The formation's reference starts now at (0.5, 2.5) along +x at 0.3 m/s; robot 1's slot is
  // 0.5 m to the right of it, where the robot is and drives as fast.
  Formation formation = test::make_formation(1);
  formation.stamp = formation.reference_time = canopen::system_now();
  formation.reference_arc_length = 0.0;
  ASSERT_FALSE(formation_pub.publish(formation));

  const Eigen::Vector2d position(0.5, 2.0);
  constexpr double kSpeed = 0.3;
  std::optional<PlannedTrajectory> plan;
  RobotState state;
  // Until the first plan arrives; 20 s is only a bound for a broken agent, not a measurement.
  for (std::uint64_t seq = 1; seq <= 2000 && !plan; ++seq) {
    state.robot_id = 1;
    state.seq = seq;
    state.stamp = canopen::system_now();
    state.pose = Pose2{position, 0.0};
    state.speed = kSpeed;
    ASSERT_FALSE(state_pub.publish(state));
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    plan = trajectory_sub.latest(1);
  }
  ASSERT_TRUE(plan.has_value()) << "no react/trajectory from robot 1";
  node.stop();

  EXPECT_EQ(plan->formation_id, 1U);
  EXPECT_LE(plan->start_time, plan->stamp);
  EXPECT_NEAR(plan->position_at(plan->start_time).x(), position.x(), 1e-9);
  EXPECT_NEAR(plan->position_at(plan->start_time).y(), position.y(), 1e-9);
  EXPECT_NEAR(plan->velocity_at(plan->start_time).x(), kSpeed, 1e-9);
  // Braking straight on to rest, then standing.
  const TimeNs end = plan->end_time();
  EXPECT_LT(plan->velocity_at(end).norm(), 1e-9);
  EXPECT_NEAR(plan->position_at(end).y(), position.y(), 1e-9);
  EXPECT_GT(plan->position_at(end).x(), position.x());
  EXPECT_LT(plan->position_at(end).x(), position.x() + kSpeed * kSpeed / 2.0);
  EXPECT_GE(node.counters().stop_plans, 1U);
  const std::optional<AgentStatus> status = status_sub.latest(1);
  ASSERT_TRUE(status.has_value());
  EXPECT_TRUE(status->mode == AgentMode::kStarting || status->mode == AgentMode::kFault ||
              status->mode == AgentMode::kStopped)
      << to_string(status->mode);
}

}  // namespace
}  // namespace react::agent
