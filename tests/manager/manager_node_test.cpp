// ManagerNode over real Fast DDS in this process, restarted while the agents follow a
// formation: with its state file it publishes that formation again, unchanged; without it, or
// with another formation there, it publishes nothing and says why; a state file it cannot read
// stops it at construction.

#include "react/manager/manager_node.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <stdexcept>
#include <string>
#include <thread>

#include "child_process.hpp"
#include "react/dds/publisher.hpp"
#include "react/dds/sample_file.hpp"
#include "react/dds/subscriber.hpp"
#include "samples.hpp"

namespace react::manager {
namespace {

TimeNs wall_now() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

class RestartedManager : public ::testing::Test {
 protected:
  RestartedManager()
      : participant_([] {
          dds::ParticipantOptions options;
          options.domain_id = test::test_domain_id();
          return options;
        }()),
        scenario_(config::load_scenario(std::string(REACT_SOURCE_DIR) +
                                        "/config/scenarios/transition.yaml")),
        statuses_(participant_),
        formations_(participant_),
        state_file_(std::filesystem::temp_directory_path() /
                    ("react_manager_node_test_" + std::to_string(::getpid()) + ".state")) {}
  ~RestartedManager() override { std::filesystem::remove(state_file_); }

  // The formation the previous manager published last: the scenario's route, id `id`.
  Formation last_formation(std::uint32_t id) const {
    const ManagerSetup setup = setup_from_scenario(scenario_);
    Formation f = test::make_formation(id);
    f.reference_path = setup.route;
    f.reference_speed = setup.speed;
    f.reference_time = wall_now();
    f.reference_arc_length = 0.0;
    return f;
  }

  // Ticks `node` while every agent reports following `formation_id`, until `done(tick)`; the
  // bound (10 s) is only for a broken node, not a measurement.
  template <class Done>
  ManagerTick tick_until(ManagerNode& node, std::uint32_t formation_id, Done done) {
    ManagerTick tick;
    for (int k = 0; k < 1000; ++k) {
      for (const config::ScenarioRobot& robot : scenario_.robots) {
        AgentStatus status;
        status.robot_id = robot.id;
        status.seq = ++seq_;
        status.stamp = wall_now();
        status.mode = AgentMode::kFollowing;
        status.formation_id = formation_id;
        EXPECT_FALSE(statuses_.publish(status));
      }
      tick = node.tick(wall_now());
      if (done(tick)) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return tick;
  }

  dds::Participant participant_;
  config::ScenarioConfig scenario_;
  dds::Publisher<dds::AgentStatusTopic> statuses_;
  dds::Subscriber<dds::FormationTopic> formations_;
  std::filesystem::path state_file_;
  std::uint64_t seq_ = 0;
};

TEST_F(RestartedManager, WithItsStateItPublishesTheFormationAgainUnchanged) {
  const Formation last = last_formation(5);
  ASSERT_TRUE(dds::save_sample<dds::FormationTopic>(state_file_, last).ok());
  ManagerNodeOptions options;
  options.state_file = state_file_;
  ManagerNode node(participant_, scenario_, options);
  const ManagerTick tick =
      tick_until(node, 5, [](const ManagerTick& t) { return t.resumed || t.error; });
  ASSERT_FALSE(tick.error) << tick.error->message;
  EXPECT_TRUE(tick.resumed);
  EXPECT_TRUE(tick.published);
  EXPECT_EQ(tick.formation_id, 5U);
  std::optional<Formation> received;
  for (int k = 0; k < 1000 && !received; ++k) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    received = formations_.latest();
  }
  ASSERT_TRUE(received.has_value());
  EXPECT_EQ(*received, last);
}

TEST_F(RestartedManager, WithoutItsStateItPublishesNothingAndSaysWhy) {
  ManagerNode node(participant_, scenario_);
  const ManagerTick tick = tick_until(node, 5, [](const ManagerTick& t) { return !!t.error; });
  ASSERT_TRUE(tick.error);
  EXPECT_NE(tick.error->message.find("the agents follow formation 5"), std::string::npos)
      << tick.error->message;
  EXPECT_NE(tick.error->message.find("no --state file"), std::string::npos);
  EXPECT_FALSE(tick.started);
  EXPECT_FALSE(tick.published);
  EXPECT_EQ(formations_.statistics().accepted, 0U);
}

TEST_F(RestartedManager, WithAnotherFormationInItsStateItPublishesNothing) {
  ASSERT_TRUE(dds::save_sample<dds::FormationTopic>(state_file_, last_formation(4)).ok());
  ManagerNodeOptions options;
  options.state_file = state_file_;
  ManagerNode node(participant_, scenario_, options);
  const ManagerTick tick = tick_until(node, 5, [](const ManagerTick& t) { return !!t.error; });
  ASSERT_TRUE(tick.error);
  EXPECT_NE(tick.error->message.find("formation 4 in its state file"), std::string::npos)
      << tick.error->message;
  EXPECT_FALSE(tick.published);
}

TEST_F(RestartedManager, AStateFileItCannotReadStopsItAtConstruction) {
  std::ofstream(state_file_) << "formation: 5\n";
  ManagerNodeOptions options;
  options.state_file = state_file_;
  try {
    ManagerNode node(participant_, scenario_, options);
    FAIL() << "a garbled state file was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(state_file_.string()), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("remove it to start afresh"), std::string::npos);
  }
}

}  // namespace
}  // namespace react::manager
