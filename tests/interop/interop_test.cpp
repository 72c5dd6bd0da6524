// The fleet's topics seen from outside, against real processes:
//  - react_inspect list, echo and hz against the running multi-process fleet, on all its topics;
//  - Eclipse Cyclone DDS, another DDS implementation (react_cyclone_peer, C, with the types its
//    idlc generates from idl/), reading what the fleet sends with the values Fast DDS delivers,
//    and writing react/obstacles that react_inspect echo accepts or rejects per reason;
//  - a Fast DDS application that announces complete TypeObjects of its own type, which crash a
//    Fast DDS 2.9 participant that does not know the type unless it drops them as REACT's do.
// Timeouts only bound how long a failure takes to show; nothing asserts speed.

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "all_topics.hpp"
#include "child_process.hpp"
#include "react/dds/participant.hpp"
#include "system_run.hpp"

namespace react::test {
namespace {

using namespace std::chrono_literals;
using nlohmann::json;

constexpr auto kGenerous = 60s;  // a loaded 2-core machine can be slow; failures are not

const std::string kInspect = REACT_INSPECT;
const std::string kCyclonePeer = REACT_CYCLONE_PEER;
const std::string kTypeObjectPeer = REACT_TYPEOBJECT_PEER;
const std::filesystem::path kConfig = std::filesystem::path(REACT_SOURCE_DIR) / "config";
constexpr std::size_t kRobots = 7;

// Who writes each topic in the simulation.
const std::string kAgents =
    "react_agent/1, react_agent/2, react_agent/3, react_agent/4, react_agent/5, react_agent/6, "
    "react_agent/7";
const std::map<std::string, std::string> kWriters = {
    {"react/agent_status", kAgents},
    {"react/formation", "react_manager"},
    {"react/map", "react_sim_bridge"},
    {"react/obstacles", "react_sim_bridge"},
    {"react/robot_state", "react_sim_bridge"},
    {"react/scan", "react_sim_bridge"},
    {"react/trajectory", kAgents},
};

// Written once and kept for late joiners (transient local), not streamed.
bool published_once(const std::string& topic) {
  return topic == "react/formation" || topic == "react/map";
}

// The environment of a child on `domain`.
std::vector<std::string> on_domain(int domain) {
  return {"REACT_DOMAIN_ID=" + std::to_string(domain)};
}

std::vector<std::string> with(std::string program, std::vector<std::string> args) {
  args.insert(args.begin(), std::move(program));
  return args;
}

// `text` with `pattern` replaced; throws if it does not occur (the shipped file changed).
std::string replaced(const std::string& text, const std::string& pattern,
                     const std::string& replacement) {
  const std::regex re(pattern);
  if (!std::regex_search(text, re)) throw std::runtime_error("no '" + pattern + "' to replace");
  return std::regex_replace(text, re, replacement);
}

// Runs `react_inspect list --duration 2` (argv, env) until `complete(lines)` holds: discovery on
// a loaded machine takes its time. Success, or the last output and why.
template <class Complete>
::testing::AssertionResult list_until(const std::vector<std::string>& argv,
                                      const std::vector<std::string>& env, Complete complete) {
  std::string output;
  const auto deadline = std::chrono::steady_clock::now() + 2 * kGenerous;
  while (std::chrono::steady_clock::now() < deadline) {
    ChildProcess list(argv, env, Stderr::kCapture);
    const std::vector<std::string> lines = list.remaining_lines(kGenerous);
    if (list.wait(kGenerous) != 0) {
      return ::testing::AssertionFailure() << "list failed: " << list.stderr_text();
    }
    if (complete(lines)) return ::testing::AssertionSuccess();
    output.clear();
    for (const std::string& line : lines) output += line + "\n";
  }
  return ::testing::AssertionFailure() << "the last list:\n" << output;
}

// The fleet of the convergence scenario, kept running until the test ends: its goal is moved
// off the route, so that the formation drives the route, then stands at its end for as long
// as the test needs, instead of ending the run at the goal.
class RunningFleet : public ::testing::Test {
 public:
  // react_inspect ARGS against the fleet (its react.yaml: domain, profile, robot ids).
  std::vector<std::string> inspect_argv(std::vector<std::string> args) const {
    args.insert(args.end(), {"--config", fleet_.config_file().string()});
    return with(kInspect, args);
  }
  ChildProcess inspect(const std::vector<std::string>& args) const {
    return ChildProcess(inspect_argv(args), env(), Stderr::kCapture);
  }
  ChildProcess cyclone(const std::vector<std::string>& args) const {
    return ChildProcess(with(kCyclonePeer, args), env(), Stderr::kCapture);
  }
  std::vector<std::string> env() const { return on_domain(fleet_.domain_id()); }

 protected:
  RunningFleet() : scenario_(endless_convergence()), fleet_(options(scenario_)) {}
  ~RunningFleet() override { std::filesystem::remove(scenario_); }

  static std::filesystem::path endless_convergence() {
    std::ifstream in(kConfig / "scenarios/convergence.yaml");
    std::stringstream text;
    text << in.rdbuf();
    std::string yaml = replaced(text.str(), "map: \\.\\./", "map: " + kConfig.string() + "/");
    yaml = replaced(yaml, "duration_s: [0-9.]+", "duration_s: 3600");
    yaml = replaced(yaml, "position: \\[7\\.6, 2\\.5\\]", "position: [7.6, 4.5]");
    const std::filesystem::path file = std::filesystem::temp_directory_path() /
                                       ("interop-" + std::to_string(test_domain_id()) + ".yaml");
    std::ofstream(file) << yaml;
    return file;
  }
  static SystemRunOptions options(const std::filesystem::path& scenario) {
    SystemRunOptions o;
    o.scenario = scenario;
    return o;
  }

  // Waits until react_inspect list shows the whole fleet: every topic with react's type and
  // the processes that write it.
  ::testing::AssertionResult wait_for_the_whole_fleet() const {
    std::map<std::string, std::string> type_of;
    for (const TopicNames& topic : every_topic()) type_of[topic.name] = topic.type_name;
    return list_until(inspect_argv({"list", "--duration", "2"}), env(),
                      [&](const std::vector<std::string>& lines) {
                        std::size_t complete = 0;
                        for (std::size_t i = 0; i + 1 < lines.size(); ++i) {
                          for (const auto& [topic, writers] : kWriters) {
                            const std::string heading = topic + " [" + type_of.at(topic) + "] ";
                            complete += lines[i].rfind(heading, 0) == 0 &&
                                        lines[i].find('(') == std::string::npos &&
                                        lines[i + 1] == "  writers: " + writers;
                          }
                        }
                        return complete == kWriters.size();
                      });
  }

  // Waits until a plan of every robot arrived: the formation has started and the fleet drives.
  ::testing::AssertionResult wait_for_every_robots_plan() const {
    ChildProcess echo = inspect({"echo", "react/trajectory", "--json"});
    std::set<int> robots;
    while (robots.size() < kRobots) {
      const std::optional<std::string> line = echo.read_line(kGenerous);
      if (!line) {
        return ::testing::AssertionFailure() << "plans of " << robots.size() << " robots only\n"
                                             << echo.stderr_text();
      }
      robots.insert(json::parse(*line).at("robot_id").get<int>());
    }
    echo.signal(SIGINT);
    echo.wait(kGenerous);
    return ::testing::AssertionSuccess();
  }

  // Stops the fleet: none of its processes may outlive the launcher.
  void TearDown() override {
    fleet_.stop();
    EXPECT_EQ(processes_using(fleet_.config_file()), 0);
  }

  std::filesystem::path scenario_;
  SystemRun fleet_;
};

// Every line `child` prints until it exits, read on a thread of its own (so that a fast topic
// never fills the pipe while the test waits for something else). Destroyed early (a failed
// assertion), it kills the child to end the thread.
class LineCollector {
 public:
  explicit LineCollector(ChildProcess& child)
      : child_(child), thread_([this] {
          while (std::optional<std::string> line = child_.read_line(kGenerous)) {
            std::lock_guard lock(mutex_);
            lines_.push_back(*line);
          }
        }) {}
  ~LineCollector() {
    if (thread_.joinable()) {
      child_.signal(SIGKILL);
      thread_.join();
    }
  }
  LineCollector(const LineCollector&) = delete;
  LineCollector& operator=(const LineCollector&) = delete;

  std::size_t size() const {
    std::lock_guard lock(mutex_);
    return lines_.size();
  }
  // Every line: the child must have exited (or be about to).
  std::vector<std::string> finish() {
    if (thread_.joinable()) thread_.join();
    std::lock_guard lock(mutex_);
    return lines_;
  }

 private:
  ChildProcess& child_;
  mutable std::mutex mutex_;
  std::vector<std::string> lines_;
  std::thread thread_;
};

// What one window of `react_inspect hz` says per robot ("  robot 3: 12 samples ..."):
// robot -> samples.
std::map<int, int> robot_samples(const std::vector<std::string>& window) {
  const std::regex robot(R"(^  robot ([0-9]+): ([0-9]+) samples?)");
  std::map<int, int> samples;
  for (const std::string& line : window) {
    std::smatch match;
    if (std::regex_search(line, match, robot)) samples[std::stoi(match[1])] = std::stoi(match[2]);
  }
  return samples;
}

// Reads `hz` window by window until one shows what a running fleet must: every robot with
// samples (keyed topics) or samples at all (a streamed unkeyed one), or any window (a topic
// written once). Then stops it; false if no such window came.
bool hz_shows_the_fleet(ChildProcess& hz, const TopicNames& topic) {
  std::vector<std::string> window;
  bool shown = false;
  while (!shown) {
    const std::optional<std::string> line = hz.read_line(kGenerous);
    if (!line) break;
    if (line->rfind("window ", 0) == 0) window.clear();
    window.push_back(*line);
    if (!topic.keyed) {
      shown = window.size() == 1 &&
              (published_once(topic.name) || line->find(": 0 samples") == std::string::npos);
    } else {
      const std::map<int, int> robots = robot_samples(window);
      shown = robots.size() == kRobots &&
              std::all_of(robots.begin(), robots.end(), [](const auto& r) { return r.second > 0; });
    }
  }
  hz.signal(SIGINT);
  return hz.wait(kGenerous) == 0 && shown;
}

TEST_F(RunningFleet, InspectListsEchoesAndMeasuresEveryTopic) {
  ASSERT_TRUE(wait_for_the_whole_fleet());
  ASSERT_TRUE(wait_for_every_robots_plan());

  // echo and hz on every topic at once.
  std::map<std::string, std::unique_ptr<ChildProcess>> echoes, rates;
  for (const TopicNames& topic : every_topic()) {
    echoes[topic.name] =
        std::make_unique<ChildProcess>(inspect_argv({"echo", topic.name, "--json", "--count",
                                                     published_once(topic.name) ? "1" : "3"}),
                                       env(), Stderr::kCapture);
    rates[topic.name] = std::make_unique<ChildProcess>(
        inspect_argv({"hz", topic.name, "--window", "1"}), env(), Stderr::kCapture);
  }
  for (auto& [topic, echo] : echoes) {
    SCOPED_TRACE(topic);
    const std::vector<std::string> lines = echo->remaining_lines(kGenerous);
    EXPECT_EQ(echo->wait(kGenerous), 0) << echo->stderr_text();
    ASSERT_EQ(lines.size(), published_once(topic) ? 1U : 3U) << echo->stderr_text();
    for (const std::string& line : lines) EXPECT_TRUE(json::parse(line).is_object()) << line;
    EXPECT_NE(echo->stderr_text().find(" printed, 0 rejected"), std::string::npos)
        << echo->stderr_text();
  }
  for (const TopicNames& topic : every_topic()) {
    SCOPED_TRACE(topic.name);
    ChildProcess& hz = *rates.at(topic.name);
    EXPECT_TRUE(hz_shows_the_fleet(hz, topic)) << hz.stderr_text();
    EXPECT_NE(hz.stderr_text().find(", 0 rejected"), std::string::npos) << hz.stderr_text();
  }
}

// Cyclone DDS's JSON (IDL field names) of a robot state against react_inspect's (domain types).
void expect_same_robot_state(const json& cyclone, const json& fast_dds) {
  EXPECT_EQ(cyclone.at("stamp_ns"), fast_dds.at("stamp"));
  EXPECT_EQ(cyclone.at("pose").at("x"), fast_dds.at("pose").at("position").at(0));
  EXPECT_EQ(cyclone.at("pose").at("y"), fast_dds.at("pose").at("position").at(1));
  EXPECT_EQ(cyclone.at("pose").at("theta"), fast_dds.at("pose").at("heading"));
  for (const char* field : {"speed", "acceleration", "steering"}) {
    EXPECT_EQ(cyclone.at(field), fast_dds.at(field)) << field;
  }
}

void expect_same_trajectory(const json& cyclone, const json& fast_dds) {
  EXPECT_EQ(cyclone.at("stamp_ns"), fast_dds.at("stamp"));
  EXPECT_EQ(cyclone.at("start_time_ns"), fast_dds.at("start_time"));
  EXPECT_EQ(cyclone.at("formation_id"), fast_dds.at("formation_id"));
  EXPECT_EQ(cyclone.at("durations"), fast_dds.at("pieces").at("durations"));
  const json& c = cyclone.at("coefficients");
  ASSERT_EQ(c.size(), 12 * cyclone.at("durations").size());
  // x c0 and y c0 of the first piece: where it starts.
  EXPECT_EQ(json::array({c.at(0), c.at(6)}), fast_dds.at("start_position"));
}

void expect_same_formation(const json& cyclone, const json& fast_dds) {
  EXPECT_EQ(cyclone.at("stamp_ns"), fast_dds.at("stamp"));
  EXPECT_EQ(cyclone.at("columns"), fast_dds.at("columns"));
  EXPECT_EQ(cyclone.at("slots"), fast_dds.at("slots"));
  const json& path = cyclone.at("reference_path");
  ASSERT_EQ(path.size(), fast_dds.at("reference_path").at("size"));
  EXPECT_EQ(path.front(), fast_dds.at("reference_path").at("first"));
  EXPECT_EQ(path.back(), fast_dds.at("reference_path").at("last"));
  EXPECT_EQ(cyclone.at("reference_speed"), fast_dds.at("reference_speed"));
  EXPECT_EQ(cyclone.at("reference_time_ns"), fast_dds.at("reference_time"));
  EXPECT_EQ(cyclone.at("reference_arc_length"), fast_dds.at("reference_arc_length"));
  EXPECT_EQ(cyclone.at("seed_step_s"), fast_dds.at("seed_step"));
  EXPECT_EQ(cyclone.at("seed_paths").size(), fast_dds.at("seed_paths").at("size"));
}

// A keyed topic read by Cyclone DDS while react_inspect echo reads it too: the samples both
// received (by robot and sequence number) carry the same values. Best-effort topics may lose a
// sample on either side, so most, not all, have to be found on both.
template <class ExpectSame>
void expect_cyclone_reads_like_fast_dds(const RunningFleet& fleet, ChildProcess echo,
                                        const std::string& topic, ExpectSame expect_same) {
  LineCollector fast_dds(echo);
  // Once echo receives, Cyclone reads 50 samples.
  const auto deadline = std::chrono::steady_clock::now() + kGenerous;
  while (fast_dds.size() == 0 && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(20ms);
  }
  ASSERT_GT(fast_dds.size(), 0U) << echo.stderr_text();
  ChildProcess reader = fleet.cyclone({"read", topic, "--count", "50", "--seconds", "60"});
  ASSERT_TRUE(reader.wait_for_line("ready", kGenerous)) << reader.stderr_text();
  const std::vector<std::string> cyclone_lines = reader.remaining_lines(kGenerous);
  EXPECT_EQ(reader.wait(kGenerous), 0) << reader.stderr_text();
  echo.signal(SIGINT);
  EXPECT_EQ(echo.wait(kGenerous), 0) << echo.stderr_text();
  std::map<std::pair<int, std::uint64_t>, json> by_key;
  for (const std::string& line : fast_dds.finish()) {
    const json j = json::parse(line);
    by_key[{j.at("robot_id").get<int>(), j.at("seq").get<std::uint64_t>()}] = j;
  }
  ASSERT_EQ(cyclone_lines.size(), 50U);
  std::size_t matched = 0;
  std::set<int> robots;
  for (const std::string& line : cyclone_lines) {
    const json c = json::parse(line);
    robots.insert(c.at("robot_id").get<int>());
    const auto it = by_key.find({c.at("robot_id").get<int>(), c.at("seq").get<std::uint64_t>()});
    if (it == by_key.end()) continue;
    SCOPED_TRACE(line);
    expect_same(c, it->second);
    ++matched;
  }
  EXPECT_GE(matched, 25U) << "of 50 samples Cyclone DDS read, " << matched
                          << " reached react_inspect echo too";
  EXPECT_GT(robots.size(), 1U);
}

TEST_F(RunningFleet, CycloneDdsReadsWhatTheFleetSends) {
  ASSERT_TRUE(wait_for_the_whole_fleet());
  ASSERT_TRUE(wait_for_every_robots_plan());
  {
    SCOPED_TRACE("react/robot_state");
    expect_cyclone_reads_like_fast_dds(*this, inspect({"echo", "react/robot_state", "--json"}),
                                       "react/robot_state", expect_same_robot_state);
  }
  {
    SCOPED_TRACE("react/trajectory");
    expect_cyclone_reads_like_fast_dds(*this, inspect({"echo", "react/trajectory", "--json"}),
                                       "react/trajectory", expect_same_trajectory);
  }
  // react/formation is reliable and transient local: a reader that joins late gets the current
  // formation. Cyclone DDS's and Fast DDS's must be the same one (unless the manager published
  // a new one in between, then both read again).
  bool compared = false;
  for (int attempt = 0; attempt < 3 && !compared; ++attempt) {
    ChildProcess reader = cyclone({"read", "react/formation", "--count", "1", "--seconds", "60"});
    ChildProcess echo = inspect({"echo", "react/formation", "--json", "--count", "1"});
    const std::vector<std::string> cyclone_lines = reader.remaining_lines(kGenerous);
    const std::vector<std::string> echo_lines = echo.remaining_lines(kGenerous);
    ASSERT_EQ(reader.wait(kGenerous), 0) << reader.stderr_text();
    ASSERT_EQ(echo.wait(kGenerous), 0) << echo.stderr_text();
    ASSERT_EQ(cyclone_lines.size(), 2U);  // "ready", then the formation
    ASSERT_EQ(echo_lines.size(), 1U);
    const json c = json::parse(cyclone_lines[1]);
    const json f = json::parse(echo_lines[0]);
    if (c.at("formation_id") != f.at("id")) continue;
    expect_same_formation(c, f);
    compared = true;
  }
  EXPECT_TRUE(compared) << "the formation changed between the readers, three times";
}

// Cyclone DDS writes react/obstacles, round after round: one well-formed sample (seq 10 r) and
// one breaking each of four rules. react_inspect echo, validating as the fleet's processes do,
// prints the well-formed ones with the values Cyclone DDS wrote and rejects the others, counted
// per reason. The first sample it gets may be an out-of-order one (seq 5): with nothing before
// it, it is in order.
TEST(CycloneDdsWriter, WellFormedSamplesAreAcceptedAndMalformedOnesRejectedPerReason) {
  const std::vector<std::string> env = on_domain(test_domain_id());
  ChildProcess echo(with(kInspect, {"echo", "react/obstacles", "--json", "--count", "10"}), env,
                    Stderr::kCapture);
  ChildProcess writer(with(kCyclonePeer, {"write-obstacles", "--malformed"}), env,
                      Stderr::kCapture);
  LineCollector written(writer);
  const std::vector<std::string> printed = echo.remaining_lines(kGenerous);
  EXPECT_EQ(echo.wait(kGenerous), 0) << echo.stderr_text();
  writer.signal(SIGTERM);
  EXPECT_EQ(writer.wait(kGenerous), 0) << writer.stderr_text();

  std::map<std::uint64_t, json> well_formed;
  for (const std::string& line : written.finish()) {
    if (line.rfind("wrote {", 0) == 0) {
      const json j = json::parse(line.substr(6));
      well_formed[j.at("seq").get<std::uint64_t>()] = j;
    }
  }
  ASSERT_EQ(printed.size(), 10U) << echo.stderr_text();
  for (std::size_t i = 0; i < printed.size(); ++i) {
    SCOPED_TRACE(printed[i]);
    const json j = json::parse(printed[i]);
    const auto seq = j.at("seq").get<std::uint64_t>();
    if (i == 0 && seq == 5) continue;  // an out-of-order sample, first to arrive
    ASSERT_EQ(well_formed.count(seq), 1U);
    const json& w = well_formed.at(seq);
    EXPECT_EQ(j.at("stamp"), w.at("stamp_ns"));
    ASSERT_EQ(j.at("obstacles").size(), w.at("obstacles").size());
    for (std::size_t k = 0; k < w.at("obstacles").size(); ++k) {
      const json& a = j.at("obstacles").at(k);
      const json& b = w.at("obstacles").at(k);
      EXPECT_EQ(a.at("id"), b.at("id"));
      EXPECT_EQ(a.at("position"), b.at("position"));
      EXPECT_EQ(a.at("velocity"), b.at("velocity"));
      EXPECT_EQ(a.at("radius"), b.at("radius"));
    }
  }
  const std::string stats = echo.stderr_text();
  for (const char* reason :
       {"non-finite number", "out of range", "duplicate id", "out-of-order sequence number"}) {
    const std::regex counted(std::string("(\\(|, )") + reason + ": [1-9]");
    EXPECT_TRUE(std::regex_search(stats, counted)) << reason << " not counted in:\n" << stats;
  }
}

// A Fast DDS application that announces complete TypeObjects of a type REACT does not know (a
// struct holding a sequence of another struct): a REACT participant hears of its endpoints and
// carries on, and react_inspect list prints its topic with its type name as a foreign one.
TEST(FastDdsTypeObjects, AnnouncingThemDoesNotCrashReactParticipants) {
  const std::vector<std::string> env = on_domain(test_domain_id());
  ChildProcess peer({kTypeObjectPeer}, env, Stderr::kCapture);
  ASSERT_TRUE(peer.wait_for_line("ready", kGenerous)) << peer.stderr_text();

  std::mutex mutex;
  std::condition_variable changed;
  std::set<std::string> writers;  // "topic [type]" of every writer discovered
  dds::ParticipantOptions options;
  options.name = "interop_test";
  options.domain_id = test_domain_id();
  dds::Participant participant(options, [&](const dds::DiscoveryEvent& event) {
    if (event.kind != dds::DiscoveryEvent::Kind::kWriterSeen) return;
    std::lock_guard lock(mutex);
    writers.insert(event.topic + " [" + event.type + "]");
    changed.notify_all();
  });
  {
    std::unique_lock lock(mutex);
    EXPECT_TRUE(changed.wait_for(
        lock, kGenerous, [&] { return writers.count("foreign/path [foreign::Path]") == 1; }));
  }

  const std::string expected =
      "foreign/path [foreign::Path] 1 writer, 1 reader (not a react topic)";
  EXPECT_TRUE(list_until(with(kInspect, {"list", "--duration", "2"}), env,
                         [&](const std::vector<std::string>& lines) {
                           return std::find(lines.begin(), lines.end(), expected) != lines.end();
                         }));
  EXPECT_FALSE(peer.wait(0ms).has_value()) << "the peer ended: " << peer.stderr_text();
}

}  // namespace
}  // namespace react::test
