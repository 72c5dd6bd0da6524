// react_dds_peer: the other process of the multi-process DDS tests. It prints "ready" once its
// entities exist and "published" after a finite publishing phase, so the test can sequence
// itself on real events instead of sleeping.

#include <react/msg/trajectoryPubSubTypes.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <iostream>
#include <limits>
#include <string>
#include <thread>

#include "all_topics.hpp"
#include "react/dds/conversion.hpp"
#include "react/dds/fastdds_qos.hpp"
#include "samples.hpp"

namespace {

using namespace std::chrono_literals;

volatile std::sig_atomic_t g_stop = 0;
volatile std::sig_atomic_t g_silence = 0;  // SIGUSR1: stop publishing, stay alive
void on_signal(int) { g_stop = 1; }
void on_silence(int) { g_silence = 1; }

void say(const char* line) {
  std::cout << line << std::endl;  // flush: the test reads it through a pipe
}

void idle() {
  while (!g_stop) std::this_thread::sleep_for(20ms);
}

int usage() {
  std::cerr << "usage: react_dds_peer MODE [--profiles FILE] [--count N]\n"
               "modes:\n"
               "  publish-all            every topic, round after round, until stopped\n"
               "  expect-all             exit 0 once every topic delivered the expected sample,\n"
               "                         1 on a differing sample, 2 after 60 s\n"
               "  publish-formations     formations 1..N, then idle\n"
               "  publish-states         robot_state of robots 1..3, round after round\n"
               "  publish-trajectories   trajectories of robots 1 and 2 at 20 Hz until SIGUSR1,\n"
               "                         then \"silent\" and idle\n"
               "  publish-large-map      one map of the largest size the IDL allows, then idle\n"
               "  print-profile          print the participant profile used, then exit\n"
               "  publish-invalid        invalid trajectories (raw Fast DDS writer), then a valid "
               "one, repeatedly\n"
               "The domain id comes from REACT_DOMAIN_ID.\n";
  return 64;
}

// Writes react::msg::Trajectory samples with a plain Fast DDS writer, bypassing the checks of
// react::dds::Publisher, to show that the subscriber rejects what it must.
int publish_invalid() {
  namespace fdds = eprosima::fastdds::dds;
  const int domain = react::dds::resolve_domain_id(std::nullopt, std::getenv("REACT_DOMAIN_ID"));
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  fdds::DomainParticipant* participant =
      factory->create_participant(domain, fdds::PARTICIPANT_QOS_DEFAULT);
  fdds::TypeSupport type(new react::msg::TrajectoryPubSubType());
  type.register_type(participant);
  fdds::Topic* topic = participant->create_topic(std::string(react::dds::TrajectoryTopic::kName),
                                                 type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
  fdds::Publisher* publisher = participant->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  fdds::DataWriter* writer = publisher->create_datawriter(
      topic, react::dds::writer_qos(react::dds::TrajectoryTopic::qos()));
  say("ready");

  std::uint64_t seq = 1000;
  while (!g_stop) {
    // One sample per rule, in the order of the test's expectations.
    react::msg::Trajectory m;
    react::dds::to_msg(react::test::make_trajectory(1, ++seq), m);
    m.coefficients()[3] = std::numeric_limits<double>::quiet_NaN();
    writer->write(&m);  // non-finite
    react::dds::to_msg(react::test::make_trajectory(1, ++seq), m);
    m.coefficients().pop_back();
    writer->write(&m);  // inconsistent size
    react::dds::to_msg(react::test::make_trajectory(99, ++seq), m);
    writer->write(&m);  // unknown robot
    react::dds::to_msg(react::test::make_trajectory(1, ++seq), m);
    m.durations()[2] = 0.0;
    writer->write(&m);  // non-positive duration
    react::dds::to_msg(react::test::make_trajectory(2, ++seq), m);
    writer->write(&m);  // valid
    react::dds::to_msg(react::test::make_trajectory(2, seq - 10), m);
    writer->write(&m);  // out of order
    say("published");
    std::this_thread::sleep_for(50ms);
  }
  participant->delete_contained_entities();
  factory->delete_participant(participant);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  std::signal(SIGUSR1, on_silence);
  if (argc < 2) return usage();
  const std::string mode = argv[1];
  react::dds::ParticipantOptions options;
  options.name = "react_dds_peer/" + mode;
  int count = 3;
  for (int i = 2; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--profiles" && i + 1 < argc) {
      options.profiles_file = argv[++i];
    } else if (arg == "--count" && i + 1 < argc) {
      count = std::atoi(argv[++i]);
    } else {
      return usage();
    }
  }

  try {
    if (mode == "publish-invalid") return publish_invalid();
    react::dds::Participant participant(options);

    if (mode == "print-profile") {
      std::cout << "profile "
                << (participant.profile_used().empty() ? "(Fast DDS defaults)"
                                                       : participant.profile_used())
                << std::endl;
      return 0;
    }
    if (mode == "publish-all") {
      react::test::AllTopicsPublisher publisher(participant);
      say("ready");
      for (std::uint64_t round = 1; !g_stop; ++round) {
        publisher.publish_round(round);
        std::this_thread::sleep_for(50ms);
      }
      return 0;
    }
    if (mode == "expect-all") {
      react::test::AllTopicsVerifier verifier(participant);
      say("ready");
      const auto deadline = std::chrono::steady_clock::now() + 60s;
      while (!verifier.complete() && std::chrono::steady_clock::now() < deadline && !g_stop) {
        if (!verifier.mismatches().empty()) break;
        std::this_thread::sleep_for(20ms);
      }
      for (const std::string& mismatch : verifier.mismatches()) std::cerr << mismatch << "\n";
      if (!verifier.mismatches().empty()) return 1;
      if (!verifier.complete()) {
        std::cerr << "verified only " << verifier.verified().size() << " of 7 topics\n";
        return 2;
      }
      return 0;
    }
    if (mode == "publish-formations") {
      react::dds::Publisher<react::dds::FormationTopic> publisher(participant);
      say("ready");
      for (int id = 1; id <= count; ++id) {
        if (auto rejection =
                publisher.publish(react::test::make_formation(static_cast<std::uint32_t>(id)))) {
          std::cerr << "formation refused: " << rejection->detail << "\n";
          return 1;
        }
      }
      say("published");
      idle();
      return 0;
    }
    if (mode == "publish-large-map") {
      react::dds::Publisher<react::dds::MapTopic> publisher(participant);
      say("ready");
      if (auto rejection = publisher.publish(react::test::make_large_map())) {
        std::cerr << "map refused: " << rejection->detail << "\n";
        return 1;
      }
      say("published");
      idle();
      return 0;
    }
    if (mode == "publish-states") {
      react::dds::Publisher<react::dds::RobotStateTopic> publisher(participant);
      say("ready");
      for (std::uint64_t seq = 1; !g_stop; ++seq) {
        for (react::RobotId robot : react::test::kPeerRobots) {
          (void)publisher.publish(react::test::make_robot_state(robot, seq));
        }
        std::this_thread::sleep_for(20ms);
      }
      return 0;
    }
    if (mode == "publish-trajectories") {
      react::dds::Publisher<react::dds::TrajectoryTopic> publisher(participant);
      say("ready");
      for (std::uint64_t seq = 1; !g_stop && !g_silence; ++seq) {
        for (react::RobotId robot : {1U, 2U}) {
          (void)publisher.publish(react::test::make_trajectory(robot, seq));
        }
        std::this_thread::sleep_for(50ms);
      }
      say("silent");
      idle();  // alive but silent: deadlines are missed, and liveliness (manual by topic) lost
      return 0;
    }
  } catch (const std::exception& error) {
    std::cerr << "react_dds_peer: " << error.what() << "\n";
    return 1;
  }
  return usage();
}
