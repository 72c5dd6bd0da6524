// The real react_inspect binary against samples this test process publishes over Fast DDS on
// its own domain. Timeouts only bound how long a failure takes to show; nothing asserts speed.

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <nlohmann/json.hpp>
#include <regex>
#include <thread>

#include "child_process.hpp"
#include "react/dds/participant.hpp"
#include "react/dds/publisher.hpp"
#include "samples.hpp"

namespace react::test {
namespace {

using namespace std::chrono_literals;
using nlohmann::json;

constexpr auto kGenerous = 60s;  // a loaded 2-core machine can be slow; failures are not

const std::string kInspect = REACT_INSPECT;
const std::string kFleetConfig = std::string(REACT_SOURCE_DIR) + "/config/react.yaml";

std::string domain() { return std::to_string(test_domain_id()); }

dds::ParticipantOptions options(const std::string& name) {
  dds::ParticipantOptions o;
  o.name = name;
  o.domain_id = test_domain_id();
  return o;
}

// react_inspect with `args`, its stdout readable through `child`, its stderr captured.
class Inspect {
 public:
  explicit Inspect(const std::vector<std::string>& args)
      : child_(command(args), {}, Stderr::kCapture) {}

  ChildProcess& child() { return child_; }

  // Every remaining line of stdout, until the process closes it.
  std::vector<std::string> remaining_lines() { return child_.remaining_lines(kGenerous); }

  bool exited() { return child_.wait(1ms).has_value(); }

  std::string stderr_text() const { return child_.stderr_text(); }

 private:
  static std::vector<std::string> command(const std::vector<std::string>& args) {
    std::vector<std::string> argv = {kInspect};
    argv.insert(argv.end(), args.begin(), args.end());
    return argv;
  }

  ChildProcess child_;
};

// Publishes with `publish(round)` until `lines` lines came from `inspect` (or it exited, or
// `kGenerous` passed), reading between rounds so that the publisher never floods the reader.
template <class Publish>
std::vector<std::string> publish_until_lines(Inspect& inspect, std::size_t lines, Publish publish) {
  std::vector<std::string> out;
  const auto deadline = std::chrono::steady_clock::now() + kGenerous;
  for (std::uint64_t round = 1; out.size() < lines && std::chrono::steady_clock::now() < deadline;
       ++round) {
    publish(round);
    if (std::optional<std::string> line = inspect.child().read_line(20ms)) {
      out.push_back(*line);
    } else if (inspect.exited()) {
      break;
    }
  }
  return out;
}

void expect_robot_state(const json& j, const RobotState& expected) {
  EXPECT_EQ(j.at("robot_id"), expected.robot_id);
  EXPECT_EQ(j.at("seq"), expected.seq);
  EXPECT_EQ(j.at("stamp"), expected.stamp);
  EXPECT_EQ(j.at("pose").at("position"),
            json::array({expected.pose.position.x(), expected.pose.position.y()}));
  EXPECT_EQ(j.at("pose").at("heading"), expected.pose.heading);
  EXPECT_EQ(j.at("speed"), expected.speed);
  EXPECT_EQ(j.at("acceleration"), expected.acceleration);
  EXPECT_EQ(j.at("steering"), expected.steering);
}

TEST(Echo, PrintsPublishedRobotStatesAsJsonLines) {
  dds::Participant participant(options("inspect_echo_test"));
  dds::Publisher<dds::RobotStateTopic> publisher(participant);
  Inspect inspect({"echo", "react/robot_state", "--count", "3", "--json", "--domain", domain()});
  ASSERT_TRUE(publisher.wait_for_readers(1, kGenerous)) << inspect.stderr_text();

  const std::vector<std::string> lines = publish_until_lines(
      inspect, 3, [&](std::uint64_t round) { publisher.publish(make_robot_state(4, round)); });
  ASSERT_EQ(lines.size(), 3U) << inspect.stderr_text();
  EXPECT_EQ(inspect.child().wait(kGenerous), 0) << inspect.stderr_text();

  std::uint64_t previous_seq = 0;
  for (const std::string& line : lines) {
    const json j = json::parse(line);  // throws (fails the test) unless it is one JSON object
    ASSERT_TRUE(j.is_object());
    const auto seq = j.at("seq").get<std::uint64_t>();
    EXPECT_GT(seq, previous_seq);
    previous_seq = seq;
    expect_robot_state(j, make_robot_state(4, seq));
  }
  const std::string err = inspect.stderr_text();
  EXPECT_NE(err.find("not found; using Fast DDS defaults"), std::string::npos) << err;
  EXPECT_NE(err.find("react/robot_state: "), std::string::npos) << err;
  EXPECT_NE(err.find("3 printed, 0 rejected"), std::string::npos) << err;
}

TEST(Echo, KeyPrintsOneRobotOnly) {
  dds::Participant participant(options("inspect_key_test"));
  dds::Publisher<dds::RobotStateTopic> publisher(participant);
  Inspect inspect(
      {"echo", "react/robot_state", "--key", "2", "--count", "2", "--json", "--domain", domain()});
  ASSERT_TRUE(publisher.wait_for_readers(1, kGenerous)) << inspect.stderr_text();

  const std::vector<std::string> lines = publish_until_lines(inspect, 2, [&](std::uint64_t round) {
    for (RobotId robot : {1U, 2U, 3U}) publisher.publish(make_robot_state(robot, round));
  });
  ASSERT_EQ(lines.size(), 2U) << inspect.stderr_text();
  for (const std::string& line : lines) EXPECT_EQ(json::parse(line).at("robot_id"), 2) << line;
  EXPECT_EQ(inspect.child().wait(kGenerous), 0);
}

// With the fleet's react.yaml, samples of a robot outside the fleet are rejected as the fleet's
// processes would reject them, and counted per reason at the end. agent_status is reliable and
// delivered in order, so the rejected sample (written first) surely arrives before the others.
TEST(Echo, CountsRejectedSamplesPerReasonOnStderr) {
  dds::Participant participant(options("inspect_reject_test"));
  dds::Publisher<dds::AgentStatusTopic> publisher(participant);
  Inspect inspect({"echo", "react/agent_status", "--count", "2", "--json", "--config", kFleetConfig,
                   "--domain", domain()});
  ASSERT_TRUE(publisher.wait_for_readers(1, kGenerous)) << inspect.stderr_text();
  ASSERT_FALSE(publisher.publish(make_agent_status(99, 1)).has_value());

  const std::vector<std::string> lines = publish_until_lines(
      inspect, 2, [&](std::uint64_t round) { publisher.publish(make_agent_status(1, round)); });
  ASSERT_EQ(lines.size(), 2U) << inspect.stderr_text();
  EXPECT_EQ(inspect.child().wait(kGenerous), 0);
  for (const std::string& line : lines) {
    const json j = json::parse(line);
    EXPECT_EQ(j.at("robot_id"), 1);
    EXPECT_EQ(j.at("mode"), "following");
  }
  const std::string err = inspect.stderr_text();
  EXPECT_NE(err.find("1 rejected (unknown robot id: 1)"), std::string::npos) << err;
  EXPECT_EQ(err.find("not found"), std::string::npos) << err;
}

TEST(Echo, StopsCleanlyAtSigint) {
  dds::Participant participant(options("inspect_sigint_test"));
  dds::Publisher<dds::RobotStateTopic> publisher(participant);
  Inspect inspect({"echo", "react/robot_state", "--domain", domain()});
  ASSERT_TRUE(publisher.wait_for_readers(1, kGenerous)) << inspect.stderr_text();

  const std::vector<std::string> lines = publish_until_lines(
      inspect, 1, [&](std::uint64_t round) { publisher.publish(make_robot_state(1, round)); });
  ASSERT_EQ(lines.size(), 1U) << inspect.stderr_text();
  EXPECT_EQ(lines[0].rfind("robot 1 seq ", 0), 0U) << lines[0];
  inspect.child().signal(SIGINT);
  EXPECT_EQ(inspect.child().wait(kGenerous), 0);
  EXPECT_NE(inspect.stderr_text().find("react/robot_state: "), std::string::npos);
}

// hz runs until SIGINT; the test waits for a window that saw robot 2, then stops it.
TEST(Hz, ReportsTheRateOfEachRobot) {
  dds::Participant participant(options("inspect_hz_test"));
  dds::Publisher<dds::RobotStateTopic> publisher(participant);
  std::atomic<bool> publishing{true};
  std::thread writer([&] {
    for (std::uint64_t seq = 1; publishing; ++seq) {
      publisher.publish(make_robot_state(1, seq));
      publisher.publish(make_robot_state(2, seq));
      std::this_thread::sleep_for(10ms);
    }
  });
  Inspect inspect({"hz", "react/robot_state", "--window", "0.2", "--domain", domain()});

  const std::regex robot_two(R"(^  robot 2: ([0-9]+) samples? [0-9.]+ Hz)");
  bool seen = false;
  std::vector<std::string> lines;
  const auto deadline = std::chrono::steady_clock::now() + kGenerous;
  while (!seen && std::chrono::steady_clock::now() < deadline) {
    std::optional<std::string> line = inspect.child().read_line(kGenerous);
    if (!line) break;
    lines.push_back(*line);
    std::smatch match;
    seen = std::regex_search(*line, match, robot_two) && std::stoul(match[1]) > 0;
  }
  inspect.child().signal(SIGINT);
  const std::optional<int> exit_code = inspect.child().wait(kGenerous);
  publishing = false;
  writer.join();
  ASSERT_TRUE(seen) << (lines.empty() ? inspect.stderr_text() : lines.back());
  EXPECT_EQ(exit_code, 0);
  EXPECT_EQ(lines.front().rfind("window ", 0), 0U) << lines.front();
}

// One run of list may miss a participant that discovery has not reached yet (a loaded
// machine); the test retries until the deadline instead of trusting one duration.
TEST(List, FindsThePublishedTopicAndItsParticipant) {
  dds::Participant participant(options("inspect_list_test"));
  dds::Publisher<dds::RobotStateTopic> publisher(participant);
  const std::string expected_topic = "react/robot_state [react::msg::RobotState] 1 writer";
  std::string output;
  bool found = false;
  const auto deadline = std::chrono::steady_clock::now() + kGenerous;
  while (!found && std::chrono::steady_clock::now() < deadline) {
    Inspect inspect({"list", "--duration", "2", "--domain", domain()});
    const std::vector<std::string> lines = inspect.remaining_lines();
    EXPECT_EQ(inspect.child().wait(kGenerous), 0) << inspect.stderr_text();
    output.clear();
    for (std::size_t i = 0; i < lines.size(); ++i) {
      output += lines[i] + "\n";
      if (lines[i].rfind(expected_topic, 0) == 0 && i + 1 < lines.size() &&
          lines[i + 1] == "  writers: inspect_list_test") {
        found = true;
      }
    }
  }
  EXPECT_TRUE(found) << output;
  EXPECT_EQ(output.rfind("domain " + domain() + ": ", 0), 0U) << output;
}

TEST(Usage, UnknownTopicIsAUsageErrorNamingTheValidOnes) {
  Inspect inspect({"echo", "react/nope"});
  EXPECT_TRUE(inspect.remaining_lines().empty());
  EXPECT_EQ(inspect.child().wait(kGenerous), 2);
  EXPECT_NE(inspect.stderr_text().find("one of: react/formation"), std::string::npos)
      << inspect.stderr_text();
}

TEST(Usage, BadArgumentsExitWithTwo) {
  for (const std::vector<std::string>& args : std::vector<std::vector<std::string>>{
           {"echo", "react/map", "--key", "1"},
           {"echo", "react/scan", "--count", "0"},
           {"hz", "react/scan", "--window", "-1"},
           {"list", "--domain", "300"},
           {},
           {"list", "--config", "/nonexistent/react.yaml"},
       }) {
    Inspect inspect(args);
    EXPECT_EQ(inspect.child().wait(kGenerous), 2) << inspect.stderr_text();
  }
}

TEST(Usage, HelpAndVersionExitWithZero) {
  Inspect help({"--help"});
  const std::vector<std::string> lines = help.remaining_lines();
  EXPECT_EQ(help.child().wait(kGenerous), 0);
  ASSERT_FALSE(lines.empty());
  EXPECT_NE(lines.front().find("react_inspect"), std::string::npos);

  Inspect version({"--version"});
  EXPECT_FALSE(version.remaining_lines().empty());
  EXPECT_EQ(version.child().wait(kGenerous), 0);
}

}  // namespace
}  // namespace react::test
