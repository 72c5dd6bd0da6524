// What DDS discovery carries of a REACT participant, and what a REACT participant reports of the
// others. The type descriptions Fast DDS 2.9 would announce are what other DDS implementations
// reject (docs/messages.md, "Interoperability"); tests/interop shows Cyclone DDS and a Fast DDS
// application that announces them against real processes.

#include <gtest/gtest.h>

#include <chrono>
#include <condition_variable>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <map>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "all_topics.hpp"
#include "child_process.hpp"
#include "react/dds/participant.hpp"

namespace react::dds {
namespace {

using namespace std::chrono_literals;
namespace fdds = eprosima::fastdds::dds;
namespace rtps = eprosima::fastrtps::rtps;

constexpr auto kGenerous = 60s;

ParticipantOptions options(const std::string& name) {
  ParticipantOptions o;
  o.name = name;
  o.domain_id = test::test_domain_id();
  return o;
}

// Waits, under `mutex`, until `done()` holds or kGenerous passed; returns done().
template <class Done>
bool wait_until(std::mutex& mutex, std::condition_variable& changed, Done done) {
  std::unique_lock lock(mutex);
  return changed.wait_for(lock, kGenerous, done);
}

// What a plain Fast DDS participant (no REACT code between it and the wire) hears of each
// remote endpoint: topic, type name, and whether any description of the type came with them.
struct Announced {
  std::string topic;
  std::string type;
  bool type_object = false;       // PID_TYPE_OBJECT, with a TypeObject in it
  bool type_identifier = false;   // PID_TYPE_IDV1, with a TypeIdentifier in it
  bool type_information = false;  // PID_TYPE_INFORMATION (XTypes 1.3), assigned
};

class PlainProbe final : public fdds::DomainParticipantListener {
 public:
  PlainProbe() {
    participant_ = fdds::DomainParticipantFactory::get_instance()->create_participant(
        test::test_domain_id(), fdds::PARTICIPANT_QOS_DEFAULT, this, fdds::StatusMask::none());
    if (participant_ == nullptr) throw std::runtime_error("cannot create the probe participant");
  }
  ~PlainProbe() override {
    fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
  }
  PlainProbe(const PlainProbe&) = delete;
  PlainProbe& operator=(const PlainProbe&) = delete;

  void on_publisher_discovery(fdds::DomainParticipant*, rtps::WriterDiscoveryInfo&& info) override {
    record(info.info);
  }
  void on_subscriber_discovery(fdds::DomainParticipant*,
                               rtps::ReaderDiscoveryInfo&& info) override {
    record(info.info);
  }

  // Waits until `count` endpoints were heard of; then every one of them.
  std::vector<Announced> wait_for(std::size_t count) {
    wait_until(mutex_, changed_, [&] { return endpoints_.size() >= count; });
    std::lock_guard lock(mutex_);
    std::vector<Announced> all;
    for (const auto& entry : endpoints_) all.push_back(entry.second);
    return all;
  }

 private:
  template <class ProxyData>
  void record(const ProxyData& data) {
    Announced a;
    a.topic = data.topicName().to_string();
    a.type = data.typeName().to_string();
    a.type_object = data.has_type() && data.type().m_type_object._d() != 0;
    a.type_identifier = data.has_type_id() && data.type_id().m_type_identifier._d() != 0;
    a.type_information = data.has_type_information() && data.type_information().assigned();
    std::lock_guard lock(mutex_);
    endpoints_[data.guid()] = a;
    changed_.notify_all();
  }

  std::mutex mutex_;
  std::condition_variable changed_;
  std::map<rtps::GUID_t, Announced> endpoints_;
  fdds::DomainParticipant* participant_ = nullptr;
};

TEST(Discovery, EndpointsAreAnnouncedByTopicAndTypeNameOnly) {
  std::map<std::string, std::string> types;
  for (const test::TopicNames& topic : test::every_topic()) types[topic.name] = topic.type_name;
  ASSERT_EQ(types.size(), 7U);
  PlainProbe probe;
  Participant participant(options("discovery_test"));
  test::AllTopicsPublisher writers(participant);
  test::AllTopicsVerifier readers(participant);

  const std::vector<Announced> endpoints = probe.wait_for(2 * types.size());
  ASSERT_EQ(endpoints.size(), 2 * types.size());
  std::map<std::string, int> per_topic;
  for (const Announced& a : endpoints) {
    SCOPED_TRACE(a.topic);
    ASSERT_EQ(types.count(a.topic), 1U);
    EXPECT_EQ(a.type, types.at(a.topic));  // topics.hpp's kTypeName is the generated type's
    EXPECT_FALSE(a.type_object);
    EXPECT_FALSE(a.type_identifier);
    EXPECT_FALSE(a.type_information);
    ++per_topic[a.topic];
  }
  for (const auto& [topic, type] : types) EXPECT_EQ(per_topic[topic], 2) << topic;
}

// The discovery callback: another participant, its writer, and both going away.
TEST(Discovery, CallbackHearsOfParticipantsAndEndpointsComingAndGoing) {
  std::mutex mutex;
  std::condition_variable changed;
  std::vector<DiscoveryEvent> events;
  Participant listener(options("discovery_listener"), [&](const DiscoveryEvent& event) {
    std::lock_guard lock(mutex);
    events.push_back(event);
    changed.notify_all();
  });
  const auto heard = [&](DiscoveryEvent::Kind kind, const std::string& name,
                         const std::string& topic) {
    return wait_until(mutex, changed, [&] {
      for (const DiscoveryEvent& e : events) {
        if (e.kind == kind && e.name == name && e.topic == topic) return true;
      }
      return false;
    });
  };
  using Kind = DiscoveryEvent::Kind;
  std::optional<Guid> writer_guid;
  {
    Participant other(options("discovery_other"));
    {
      Publisher<RobotStateTopic> writer(other);
      ASSERT_TRUE(heard(Kind::kParticipantSeen, "discovery_other", ""));
      ASSERT_TRUE(heard(Kind::kWriterSeen, "", "react/robot_state"));
      std::lock_guard lock(mutex);
      for (const DiscoveryEvent& e : events) {
        if (e.kind == Kind::kWriterSeen) {
          EXPECT_EQ(e.type, "react::msg::RobotState");
          writer_guid = e.guid;
        }
      }
    }
    EXPECT_TRUE(heard(Kind::kWriterGone, "", "react/robot_state"));
  }
  EXPECT_TRUE(heard(Kind::kParticipantGone, "discovery_other", ""));
  ASSERT_TRUE(writer_guid.has_value());
  std::lock_guard lock(mutex);
  for (const DiscoveryEvent& e : events) {
    if (e.kind == Kind::kParticipantSeen && e.name == "discovery_other") {
      // The writer's GUID starts with its participant's prefix.
      EXPECT_TRUE(std::equal(e.guid.begin(), e.guid.begin() + 12, writer_guid->begin()));
    }
  }
}

}  // namespace
}  // namespace react::dds
