#include "react/dds/participant.hpp"

#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <set>
#include <thread>

#include "child_process.hpp"
#include "react/config/planner.hpp"
#include "react/config/system.hpp"
#include "react/dds/publisher.hpp"
#include "react/dds/subscriber.hpp"
#include "samples.hpp"

namespace react::dds {
namespace {

using namespace std::chrono_literals;

const std::string kProfilesDir = std::string(REACT_SOURCE_DIR) + "/config/dds/";

ParticipantOptions with_profiles(const std::string& file) {
  ParticipantOptions options;
  options.name = "participant_test";
  options.domain_id = test::test_domain_id();
  options.profiles_file = file;
  return options;
}

// The IPv4 UDP sockets of this process whose receive buffer (SO_RCVBUF) is >= `bytes`.
int udp_sockets_receiving_at_least(int bytes) {
  int count = 0;
  for (const auto& entry : std::filesystem::directory_iterator("/proc/self/fd")) {
    std::error_code error;
    const std::string target = std::filesystem::read_symlink(entry.path(), error).string();
    if (error || target.rfind("socket:", 0) != 0) continue;
    const int fd = std::stoi(entry.path().filename().string());
    int type = 0, buffer = 0;
    socklen_t length = sizeof type;
    if (::getsockopt(fd, SOL_SOCKET, SO_TYPE, &type, &length) != 0 || type != SOCK_DGRAM) continue;
    sockaddr_storage address{};
    socklen_t address_length = sizeof address;
    if (::getsockname(fd, reinterpret_cast<sockaddr*>(&address), &address_length) != 0 ||
        address.ss_family != AF_INET) {
      continue;
    }
    length = sizeof buffer;
    if (::getsockopt(fd, SOL_SOCKET, SO_RCVBUF, &buffer, &length) == 0 && buffer >= bytes) ++count;
  }
  return count;
}

// One profiles file per process (Fast DDS's registry is process-wide): one test each.
class ShippedProfile : public ::testing::TestWithParam<std::string> {};

TEST_P(ShippedProfile, ConfiguresTheParticipant) {
  // The profiles ask for 4 MiB receive buffers; Linux caps them at net.core.rmem_max and
  // reports twice the size granted. Where rmem_max is not above the default size
  // (rmem_default), every socket gets that and the check below cannot tell.
  long long rmem_max = 0, rmem_default = 0;
  std::ifstream("/proc/sys/net/core/rmem_max") >> rmem_max;
  std::ifstream("/proc/sys/net/core/rmem_default") >> rmem_default;
  const int granted = 2 * static_cast<int>(std::min(rmem_max, 4LL << 20));
  const int before = udp_sockets_receiving_at_least(granted);

  Participant participant(with_profiles(kProfilesDir + GetParam()));
  EXPECT_EQ(participant.profile_used(), "react_participant");
  EXPECT_EQ(participant.domain_id(), test::test_domain_id());
  // Its listening sockets (discovery multicast and unicast, user unicast at least).
  if (rmem_max > rmem_default) {
    EXPECT_GE(udp_sockets_receiving_at_least(granted) - before, 3)
        << "net.core.rmem_max " << rmem_max;
  }
  // The same file again is fine; another file is refused rather than silently ignored.
  Participant second(with_profiles(kProfilesDir + GetParam()));
  EXPECT_EQ(second.profile_used(), "react_participant");
  const std::string other =
      GetParam() == "shared_memory.xml" ? "udp_only.xml" : "shared_memory.xml";
  EXPECT_THROW(Participant third(with_profiles(kProfilesDir + other)), DdsError);
}

INSTANTIATE_TEST_SUITE_P(ConfigDds, ShippedProfile,
                         ::testing::Values("shared_memory.xml", "udp_only.xml"),
                         [](const auto& param_info) {
                           return param_info.param == "shared_memory.xml"
                                      ? std::string("SharedMemory")
                                      : std::string("UdpOnly");
                         });

// What every process does at start-up: the participant and the roster from config/react.yaml.
TEST(TrajectoryTopic, DeadlineIsTheOnePlannerYamlKeepsPlansWithin) {
  ASSERT_TRUE(TrajectoryTopic::qos().deadline.has_value());
  EXPECT_EQ(std::chrono::duration<double>(*TrajectoryTopic::qos().deadline).count(),
            config::kTrajectoryDeadlineS);
}

TEST(Participant, BuiltFromTheShippedSystemConfig) {
  const config::SystemConfig system =
      config::load_system(std::string(REACT_SOURCE_DIR) + "/config/react.yaml");
  ParticipantOptions options;
  options.name = "participant_test";
  options.domain_id = system.dds.domain_id.value_or(test::test_domain_id());
  options.profiles_file = system.dds.profiles_file.value_or("").string();
  options.profile = system.dds.participant_profile;
  Participant participant(options);
  EXPECT_EQ(participant.profile_used(), "react_participant");

  const RobotRoster roster(system.fleet.robot_ids());
  Publisher<RobotStateTopic> publisher(participant, {roster, {}});
  EXPECT_FALSE(publisher.publish(test::make_robot_state(7, 1)).has_value());
  EXPECT_EQ(publisher.publish(test::make_robot_state(8, 1))->reason, RejectReason::kUnknownRobot);
}

TEST(Participant, WarnsWhenTheKernelCapsTheReceiveBuffers) {
  EXPECT_EQ(receive_buffer_warning(4194304, 212992),
            "the DDS profile asks for 4194304-byte socket receive buffers, but "
            "net.core.rmem_max is 212992: the kernel grants that, and bursts may be dropped "
            "(sysctl -w net.core.rmem_max=4194304)");
  EXPECT_FALSE(receive_buffer_warning(4194304, 4194304).has_value());
  EXPECT_FALSE(receive_buffer_warning(0, 212992).has_value());    // the kernel's default asked
  EXPECT_FALSE(receive_buffer_warning(4194304, -1).has_value());  // limit unknown
}

TEST(Participant, FallsBackToFastDdsDefaults) {
  Participant participant(with_profiles(""));
  EXPECT_EQ(participant.profile_used(), "");
}

TEST(Participant, MissingProfilesFileIsAClearError) {
  try {
    Participant participant(with_profiles("/nonexistent/profiles.xml"));
    FAIL() << "created a participant from a missing file";
  } catch (const DdsError& error) {
    EXPECT_STREQ(error.what(), "dds.profiles_file: /nonexistent/profiles.xml: no such file");
  }
}

TEST(Participant, MissingProfileNameIsAClearError) {
  ParticipantOptions options = with_profiles(kProfilesDir + "shared_memory.xml");
  options.profile = "no_such_profile";
  try {
    Participant participant(options);
    FAIL() << "created a participant from a missing profile";
  } catch (const DdsError& error) {
    EXPECT_NE(std::string(error.what()).find("has no participant profile 'no_such_profile'"),
              std::string::npos)
        << error.what();
  }
}

// The publisher validates what it writes: invalid and out-of-order samples are refused and
// counted, valid ones are written.
TEST(Publisher, RefusesInvalidAndOutOfOrderSamples) {
  Participant participant(with_profiles(""));
  Publisher<TrajectoryTopic> publisher(participant, {RobotRoster{1, 2}, {}});
  EXPECT_FALSE(publisher.publish(test::make_trajectory(1, 5)).has_value());
  PlannedTrajectory broken = test::make_trajectory(1, 6);
  broken.pieces[0].duration = -1.0;
  ASSERT_TRUE(publisher.publish(broken).has_value());
  EXPECT_EQ(publisher.publish(broken)->reason, RejectReason::kNonPositiveDuration);
  EXPECT_EQ(publisher.publish(test::make_trajectory(1, 5))->reason, RejectReason::kOutOfOrder);
  EXPECT_EQ(publisher.publish(test::make_trajectory(3, 1))->reason, RejectReason::kUnknownRobot);
  const PublisherStatistics stats = publisher.statistics();
  EXPECT_EQ(stats.published, 1U);
  EXPECT_EQ(stats.refused.total(), 4U);
}

// In one process: a writer that stops writing is told it missed its offered deadline, naming
// the robot; the reader is told too.
TEST(Publisher, OfferedDeadlineMissedNamesTheRobot) {
  Participant participant(with_profiles(""));
  std::mutex mutex;
  std::set<RobotId> writer_missed;
  Publisher<TrajectoryTopic>::Options options;
  options.on_event = [&](const EndpointEvent& event) {
    std::lock_guard lock(mutex);
    if (event.kind == EventKind::kDeadlineMissed) {
      writer_missed.insert(event.robot_ids.begin(), event.robot_ids.end());
    }
  };
  Publisher<TrajectoryTopic> publisher(participant, options);
  Subscriber<TrajectoryTopic> subscriber(participant);
  ASSERT_TRUE(publisher.wait_for_readers(1, 60s));
  ASSERT_FALSE(publisher.publish(test::make_trajectory(3, 1)).has_value());
  const auto deadline = std::chrono::steady_clock::now() + 60s;
  while (std::chrono::steady_clock::now() < deadline) {
    {
      std::lock_guard lock(mutex);
      if (writer_missed.count(3) > 0 && subscriber.statistics().deadline_missed > 0) break;
    }
    std::this_thread::sleep_for(10ms);
  }
  std::lock_guard lock(mutex);
  EXPECT_EQ(writer_missed, std::set<RobotId>{3});
  EXPECT_GT(subscriber.statistics().deadline_missed, 0U);
  ASSERT_TRUE(subscriber.latest(3).has_value());
  EXPECT_EQ(*subscriber.latest(3), test::make_trajectory(3, 1));
}

// Keyed topics hold one instance per robot for a whole fleet, not Fast DDS's default of 10.
TEST(KeyedTopic, CarriesMoreThanTenRobots) {
  Participant participant(with_profiles(""));
  Publisher<RobotStateTopic> publisher(participant);
  Subscriber<RobotStateTopic> subscriber(participant);
  ASSERT_TRUE(publisher.wait_for_readers(1, 60s));
  constexpr RobotId kRobots = 40;
  const auto deadline = std::chrono::steady_clock::now() + 60s;
  for (std::uint64_t seq = 1; std::chrono::steady_clock::now() < deadline; ++seq) {
    for (RobotId robot = 1; robot <= kRobots; ++robot) {
      ASSERT_FALSE(publisher.publish(test::make_robot_state(robot, seq)).has_value());
    }
    if (subscriber.latest_per_key().size() == kRobots) break;
    std::this_thread::sleep_for(10ms);
  }
  EXPECT_EQ(subscriber.latest_per_key().size(), kRobots);
  EXPECT_EQ(publisher.statistics().write_failures, 0U);
}

// Publishing while the deadline timer fires for other instances must not deadlock (the
// listener and publish() used to take each other's locks in opposite order).
TEST(Publisher, PublishesWhileDeadlinesFire) {
  Participant participant(with_profiles(""));
  std::atomic<int> deadline_events{0};
  Publisher<TrajectoryTopic>::Options options;
  options.on_event = [&](const EndpointEvent& event) {
    if (event.kind == EventKind::kDeadlineMissed) ++deadline_events;
  };
  Publisher<TrajectoryTopic> publisher(participant, options);
  Subscriber<TrajectoryTopic> subscriber(participant);
  ASSERT_TRUE(publisher.wait_for_readers(1, 60s));
  // Ten robots written about once per deadline period (200 ms): misses keep firing.
  for (std::uint64_t round = 1; round <= 25; ++round) {
    for (RobotId robot = 1; robot <= 10; ++robot) {
      ASSERT_FALSE(publisher.publish(test::make_trajectory(robot, round)).has_value());
      std::this_thread::sleep_for(20ms + std::chrono::milliseconds(robot % 3));
    }
  }
  EXPECT_EQ(publisher.statistics().published, 250U);
  EXPECT_GT(deadline_events.load(), 0);
}

// A subscriber destroyed while samples arrive must not deadlock with the delivering thread.
TEST(Subscriber, DestroyedWhileReceiving) {
  Participant participant(with_profiles(""));
  Publisher<RobotStateTopic> publisher(participant);
  std::atomic<bool> stop{false};
  std::thread writer([&] {
    for (std::uint64_t seq = 1; !stop; ++seq) {
      for (RobotId robot = 1; robot <= 5; ++robot) {
        (void)publisher.publish(test::make_robot_state(robot, seq));
      }
    }
  });
  int received = 0;
  for (int lifetime = 0; lifetime < 40; ++lifetime) {
    Subscriber<RobotStateTopic> subscriber(participant);
    const auto deadline = std::chrono::steady_clock::now() + 60s;
    while (subscriber.statistics().accepted == 0 && std::chrono::steady_clock::now() < deadline) {
      std::this_thread::sleep_for(1ms);
    }
    received += subscriber.statistics().accepted > 0 ? 1 : 0;
  }
  stop = true;
  writer.join();
  EXPECT_EQ(received, 40);
}

}  // namespace
}  // namespace react::dds
