// Two real processes exchange samples over Fast DDS (real discovery and transport on this
// machine). Timeouts only bound how long a failure takes to show; nothing asserts speed.

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <map>
#include <mutex>
#include <thread>
#include <vector>

#include "all_topics.hpp"
#include "child_process.hpp"
#include "react/dds/participant.hpp"
#include "react/dds/publisher.hpp"
#include "react/dds/subscriber.hpp"
#include "samples.hpp"

namespace react::test {
namespace {

using namespace std::chrono_literals;

constexpr auto kGenerous = 60s;  // a loaded 2-core machine can be slow; failures are not

const std::string kPeer = REACT_DDS_PEER;
const std::string kProfilesDir = std::string(REACT_SOURCE_DIR) + "/config/dds/";

std::vector<std::string> peer_env() {
  return {"REACT_DOMAIN_ID=" + std::to_string(test_domain_id())};
}

dds::ParticipantOptions options(const std::string& profiles_file = {}) {
  dds::ParticipantOptions o;
  o.name = "multiprocess_test";
  o.domain_id = test_domain_id();
  o.profiles_file = profiles_file;
  return o;
}

template <class Predicate>
bool eventually(Predicate predicate, std::chrono::milliseconds timeout = kGenerous) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < deadline) {
    if (predicate()) return true;
    std::this_thread::sleep_for(10ms);
  }
  return predicate();
}

class ExchangeEveryTopic : public ::testing::TestWithParam<std::string> {};

// The peer publishes every topic; this process receives each and compares it with what the
// peer must have sent.
TEST_P(ExchangeEveryTopic, PeerToTest) {
  const std::string profiles = GetParam().empty() ? "" : kProfilesDir + GetParam();
  std::vector<std::string> argv = {kPeer, "publish-all"};
  if (!profiles.empty()) argv.insert(argv.end(), {"--profiles", profiles});
  ChildProcess peer(argv, peer_env());
  ASSERT_TRUE(peer.wait_for_line("ready", kGenerous));

  dds::Participant participant(options(profiles));
  AllTopicsVerifier verifier(participant);
  EXPECT_TRUE(eventually([&] { return verifier.complete() || !verifier.mismatches().empty(); }));
  EXPECT_EQ(verifier.verified().size(), 7U);
  EXPECT_TRUE(verifier.mismatches().empty()) << verifier.mismatches().front();
}

// This process publishes every topic; the peer receives, compares, and exits 0 when all match.
TEST_P(ExchangeEveryTopic, TestToPeer) {
  const std::string profiles = GetParam().empty() ? "" : kProfilesDir + GetParam();
  std::vector<std::string> argv = {kPeer, "expect-all"};
  if (!profiles.empty()) argv.insert(argv.end(), {"--profiles", profiles});
  ChildProcess peer(argv, peer_env());
  ASSERT_TRUE(peer.wait_for_line("ready", kGenerous));

  dds::Participant participant(options(profiles));
  AllTopicsPublisher publisher(participant);
  std::optional<int> exit_code;
  for (std::uint64_t round = 1; !exit_code && round < 2000; ++round) {
    publisher.publish_round(round);
    exit_code = peer.wait(50ms);
  }
  ASSERT_TRUE(exit_code.has_value()) << "the peer never finished";
  EXPECT_EQ(*exit_code, 0) << "1: a sample differed, 2: a topic never arrived";
}

INSTANTIATE_TEST_SUITE_P(Profiles, ExchangeEveryTopic,
                         ::testing::Values("", "shared_memory.xml", "udp_only.xml"),
                         [](const auto& param_info) {
                           return param_info.param.empty() ? std::string("FastDdsDefaults")
                                  : param_info.param == "shared_memory.xml"
                                      ? std::string("SharedMemoryXml")
                                      : std::string("UdpOnlyXml");
                         });

// Without a configured profiles file, the file named by FASTRTPS_DEFAULT_PROFILES_FILE provides
// the participant profile; without either, Fast DDS's defaults apply.
TEST(Participant, ProfileFromTheFastDdsEnvironmentVariable) {
  std::vector<std::string> env = peer_env();
  env.push_back("FASTRTPS_DEFAULT_PROFILES_FILE=" + kProfilesDir + "udp_only.xml");
  ChildProcess with_env({kPeer, "print-profile"}, env);
  EXPECT_EQ(with_env.read_line(kGenerous), "profile react_participant");
  EXPECT_EQ(with_env.wait(kGenerous), 0);

  ChildProcess without({kPeer, "print-profile"}, peer_env());
  EXPECT_EQ(without.read_line(kGenerous), "profile (Fast DDS defaults)");
  EXPECT_EQ(without.wait(kGenerous), 0);
}

// A subscriber created after the manager published formations 1..3 receives the last one
// (transient-local, keep-last 1) and nothing older.
TEST(Formation, LateJoiningSubscriberReceivesTheLastFormation) {
  ChildProcess peer({kPeer, "publish-formations", "--count", "3"}, peer_env());
  ASSERT_TRUE(peer.wait_for_line("ready", kGenerous));
  ASSERT_TRUE(peer.wait_for_line("published", kGenerous));

  dds::Participant participant(options());
  std::mutex mutex;
  std::vector<std::uint32_t> received;
  dds::Subscriber<dds::FormationTopic>::Options sub_options;
  sub_options.on_sample = [&](const Formation& f) {
    std::lock_guard lock(mutex);
    received.push_back(f.id);
  };
  dds::Subscriber<dds::FormationTopic> subscriber(participant, sub_options);
  ASSERT_TRUE(eventually([&] { return subscriber.latest().has_value(); }));

  EXPECT_EQ(*subscriber.latest(), make_formation(3));
  std::lock_guard lock(mutex);
  EXPECT_EQ(received, std::vector<std::uint32_t>{3});
  EXPECT_EQ(subscriber.statistics().rejected.total(), 0U);
}

// The largest map the IDL allows (4 MiB) reaches a subscriber that joins after it was written:
// fragmentation and transient-local history hold for large samples.
TEST(Map, LargestMapReachesALateJoiner) {
  ChildProcess peer({kPeer, "publish-large-map"}, peer_env());
  ASSERT_TRUE(peer.wait_for_line("ready", kGenerous));
  ASSERT_TRUE(peer.wait_for_line("published", kGenerous));

  dds::Participant participant(options());
  dds::Subscriber<dds::MapTopic> subscriber(participant);
  ASSERT_TRUE(eventually([&] { return subscriber.latest().has_value(); }));
  EXPECT_TRUE(*subscriber.latest() == make_large_map());
}

// robot_state is keyed by robot: the cache holds one entry per robot, the latest one.
TEST(RobotState, KeyedCacheKeepsOneLatestSamplePerRobot) {
  ChildProcess peer({kPeer, "publish-states"}, peer_env());
  ASSERT_TRUE(peer.wait_for_line("ready", kGenerous));

  dds::Participant participant(options());
  std::mutex mutex;
  std::map<RobotId, std::uint64_t> highest_seen;
  dds::Subscriber<dds::RobotStateTopic>::Options sub_options;
  sub_options.roster = dds::RobotRoster(kPeerRobots);
  sub_options.on_sample = [&](const RobotState& s) {
    std::lock_guard lock(mutex);
    highest_seen[s.robot_id] = std::max(highest_seen[s.robot_id], s.seq);
  };
  dds::Subscriber<dds::RobotStateTopic> subscriber(participant, sub_options);
  ASSERT_TRUE(eventually([&] {
    std::lock_guard lock(mutex);
    return highest_seen.size() == 3 && highest_seen[1] >= 10 && highest_seen[2] >= 10 &&
           highest_seen[3] >= 10;
  }));
  std::map<RobotId, std::uint64_t> before;
  {
    std::lock_guard lock(mutex);
    before = highest_seen;
  }
  const std::vector<RobotState> latest = subscriber.latest_per_key();
  ASSERT_EQ(latest.size(), 3U);
  for (std::size_t i = 0; i < latest.size(); ++i) {
    const RobotState& state = latest[i];
    EXPECT_EQ(state.robot_id, kPeerRobots[i]);
    EXPECT_GE(state.seq, before[state.robot_id]) << "the cache holds an older sample";
    EXPECT_EQ(state, make_robot_state(state.robot_id, state.seq));
  }
  EXPECT_FALSE(subscriber.latest(4).has_value());
  EXPECT_EQ(subscriber.statistics().rejected.total(), 0U);
}

// Content filters (RobotFilter) across processes: one subscriber gets only robot 2's states,
// another robot 2's all and the others' at most one per 100 ms of their stamps (the peer
// stamps every 20 ms). Nothing else reaches either, and the unfiltered subscriber still gets
// everything.
TEST(RobotState, ContentFiltersDeliverOnlyWhatTheReaderWants) {
  ChildProcess peer({kPeer, "publish-states"}, peer_env());
  ASSERT_TRUE(peer.wait_for_line("ready", kGenerous));

  dds::Participant participant(options());
  std::mutex mutex;
  std::map<RobotId, std::vector<TimeNs>> only_two, decimated, all;
  const auto recorder = [&](std::map<RobotId, std::vector<TimeNs>>& into) {
    dds::Subscriber<dds::RobotStateTopic>::Options o;
    o.on_sample = [&mutex, &into](const RobotState& s) {
      std::lock_guard lock(mutex);
      into[s.robot_id].push_back(s.stamp);
    };
    return o;
  };
  auto only_options = recorder(only_two);
  only_options.filter = dds::RobotFilter::only(2);
  auto decimated_options = recorder(decimated);
  constexpr TimeNs kPeriod = 100'000'000;
  decimated_options.filter = dds::RobotFilter::with_others_every(2, kPeriod);
  dds::Subscriber<dds::RobotStateTopic> only_sub(participant, only_options);
  dds::Subscriber<dds::RobotStateTopic> decimated_sub(participant, decimated_options);
  dds::Subscriber<dds::RobotStateTopic> all_sub(participant, recorder(all));
  ASSERT_TRUE(eventually([&] {
    std::lock_guard lock(mutex);
    return only_two[2].size() >= 40 && decimated[2].size() >= 40 && decimated[1].size() >= 4 &&
           decimated[3].size() >= 4 && all[1].size() >= 40 && all[3].size() >= 40;
  }));
  std::lock_guard lock(mutex);
  EXPECT_EQ(only_two.size(), 1U) << "states of other robots reached the robot-2-only reader";
  EXPECT_EQ(only_sub.latest_per_key().size(), 1U);
  for (const RobotId other : {1U, 3U}) {
    const std::vector<TimeNs>& stamps = decimated[other];
    for (std::size_t i = 1; i < stamps.size(); ++i) {
      EXPECT_GE(stamps[i] - stamps[i - 1], kPeriod) << "robot " << other << ", sample " << i;
    }
  }
  // Robot 2's own states are not decimated: most arrive 20 ms apart.
  const std::vector<TimeNs>& own = decimated[2];
  std::size_t close = 0;
  for (std::size_t i = 1; i < own.size(); ++i) close += own[i] - own[i - 1] < kPeriod ? 1 : 0;
  EXPECT_GT(close, own.size() / 2);
  EXPECT_EQ(only_sub.statistics().rejected.total(), 0U);
  EXPECT_EQ(decimated_sub.statistics().rejected.total(), 0U);
}

// Trajectories stop (the writer's process stays alive): the subscriber is told which robots
// missed the deadline and, a lease later, that their writer is no longer alive (liveliness is
// manual by topic: a writer is alive while it writes). The process dies: nothing comes back.
TEST(Trajectory, DeadlineMissedAndLivelinessLostReachTheCaller) {
  ChildProcess peer({kPeer, "publish-trajectories"}, peer_env());
  ASSERT_TRUE(peer.wait_for_line("ready", kGenerous));

  dds::Participant participant(options());
  std::mutex mutex;
  std::set<RobotId> deadline_missed;
  std::set<RobotId> liveliness_lost;
  int alive_writers = -1;
  dds::Subscriber<dds::TrajectoryTopic>::Options sub_options;
  sub_options.roster = dds::RobotRoster(kPeerRobots);
  std::vector<std::string> log;  // every event, for the failure message
  sub_options.on_event = [&](const dds::EndpointEvent& event) {
    std::lock_guard lock(mutex);
    std::string robots;
    for (RobotId id : event.robot_ids) robots += " " + std::to_string(id);
    log.push_back(std::string(to_string(event.kind)) + " count " + std::to_string(event.count) +
                  " change " + std::to_string(event.change) + " robots" + robots);
    if (event.kind == dds::EventKind::kDeadlineMissed) {
      deadline_missed.insert(event.robot_ids.begin(), event.robot_ids.end());
    }
    if (event.kind == dds::EventKind::kLivelinessChanged) {
      alive_writers = event.count;
      if (event.change < 0) liveliness_lost.insert(event.robot_ids.begin(), event.robot_ids.end());
    }
  };
  dds::Subscriber<dds::TrajectoryTopic> subscriber(participant, sub_options);
  // The peer publishes until both robots' trajectories have arrived, then falls silent.
  ASSERT_TRUE(eventually([&] { return subscriber.latest(1) && subscriber.latest(2); }));
  // Its writes keep the writer alive.
  EXPECT_TRUE(eventually([&] {
    std::lock_guard lock(mutex);
    return alive_writers == 1;
  }));
  {
    std::lock_guard lock(mutex);
    deadline_missed.clear();  // a loaded machine may have delayed a sample already
  }
  peer.signal(SIGUSR1);
  ASSERT_TRUE(peer.wait_for_line("silent", kGenerous));
  EXPECT_TRUE(eventually([&] {
    std::lock_guard lock(mutex);
    return deadline_missed == std::set<RobotId>{1, 2};
  }));
  const auto events = [&] {
    std::lock_guard lock(mutex);
    std::string all;
    for (const std::string& line : log) all += line + "\n";
    return all;
  };
  EXPECT_TRUE(eventually([&] {
    std::lock_guard lock(mutex);
    return alive_writers == 0 && liveliness_lost == std::set<RobotId>{1, 2};
  })) << events();
  EXPECT_FALSE(peer.wait(std::chrono::milliseconds(0)).has_value()) << "the peer exited";

  peer.signal(SIGKILL);
  EXPECT_EQ(peer.wait(kGenerous), 128 + SIGKILL);
  std::lock_guard lock(mutex);
  EXPECT_EQ(alive_writers, 0) << events();
}

// A peer writes invalid trajectories with a plain Fast DDS writer: each is rejected and counted
// under its reason; only the valid ones reach the cache and the callback.
TEST(Trajectory, InvalidSamplesFromAnotherProcessAreRejectedPerReason) {
  ChildProcess peer({kPeer, "publish-invalid"}, peer_env());
  ASSERT_TRUE(peer.wait_for_line("ready", kGenerous));

  dds::Participant participant(options());
  std::atomic<int> invalid_delivered{0};
  std::atomic<int> delivered{0};
  dds::Subscriber<dds::TrajectoryTopic>::Options sub_options;
  sub_options.roster = dds::RobotRoster(kPeerRobots);
  sub_options.on_sample = [&](const PlannedTrajectory& t) {
    ++delivered;
    if (!(t == make_trajectory(t.robot_id, t.seq))) ++invalid_delivered;
  };
  dds::Subscriber<dds::TrajectoryTopic> subscriber(participant, sub_options);
  using dds::RejectReason;
  ASSERT_TRUE(eventually([&] {
    const dds::RejectionCounts counts = subscriber.statistics().rejected;
    return counts[RejectReason::kNonFinite] > 0 && counts[RejectReason::kInconsistentSize] > 0 &&
           counts[RejectReason::kUnknownRobot] > 0 &&
           counts[RejectReason::kNonPositiveDuration] > 0 &&
           counts[RejectReason::kOutOfOrder] > 0 && delivered > 0;
  }));
  EXPECT_EQ(invalid_delivered, 0);
  EXPECT_FALSE(subscriber.latest(1).has_value()) << "every robot-1 sample was invalid";
  EXPECT_FALSE(subscriber.latest(99).has_value());
  ASSERT_TRUE(subscriber.latest(2).has_value());
  EXPECT_EQ(*subscriber.latest(2), make_trajectory(2, subscriber.latest(2)->seq));
}

}  // namespace
}  // namespace react::test
