#pragma once

#include <array>

// Internal: the Fast DDS side of a Participant, shared by publishers and subscribers.

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/ContentFilteredTopic.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <map>
#include <mutex>
#include <set>
#include <string>
#include <utility>

#include "react/dds/participant.hpp"
#include "robot_filter.hpp"

namespace react::dds {

namespace fdds = eprosima::fastdds::dds;

// Every participant's listener (for discovery only: its status mask is empty). It drops the
// type descriptions remote endpoints announce before Fast DDS acts on them (participant.hpp),
// and reports discovery to the participant's DiscoveryCallback.
// The DDS Security identity of each remote participant (the CN of its authenticated
// certificate, "agent3"), by its GUID prefix: kept from its discovery to its removal, read by the
// subscribers (kOtherRobotsIdentity). Thread-safe.
class Identities {
 public:
  using Prefix = std::array<std::uint8_t, 12>;
  void set(const Prefix& prefix, std::string identity) {
    std::lock_guard lock(mutex_);
    by_prefix_[prefix] = std::move(identity);
  }
  void erase(const Prefix& prefix) {
    std::lock_guard lock(mutex_);
    by_prefix_.erase(prefix);
  }
  std::string of(const Prefix& prefix) const {  // "" if unknown
    std::lock_guard lock(mutex_);
    const auto it = by_prefix_.find(prefix);
    return it == by_prefix_.end() ? std::string() : it->second;
  }

 private:
  mutable std::mutex mutex_;
  std::map<Prefix, std::string> by_prefix_;
};

class DiscoveryListener final : public fdds::DomainParticipantListener {
 public:
  Identities identities;  // filled on participant discovery

  explicit DiscoveryListener(DiscoveryCallback on_discovery)
      : on_discovery_(std::move(on_discovery)) {}

  void on_participant_discovery(fdds::DomainParticipant* participant,
                                eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override;
  void on_publisher_discovery(fdds::DomainParticipant* participant,
                              eprosima::fastrtps::rtps::WriterDiscoveryInfo&& info) override;
  void on_subscriber_discovery(fdds::DomainParticipant* participant,
                               eprosima::fastrtps::rtps::ReaderDiscoveryInfo&& info) override;

 private:
  template <class ProxyData>
  void report_endpoint(const ProxyData& data, DiscoveryEvent::Kind kind);

  DiscoveryCallback on_discovery_;
};

struct Participant::Impl {
  explicit Impl(DiscoveryCallback on_discovery) : discovery(std::move(on_discovery)) {}

  // Declared first, destroyed last: Fast DDS calls it until the participant is deleted.
  DiscoveryListener discovery;

  fdds::DomainParticipant* participant = nullptr;
  fdds::Publisher* publisher = nullptr;
  fdds::Subscriber* subscriber = nullptr;
  int domain_id = 0;
  std::string name;
  std::string profile_used;
  bool secured = false;  // DDS Security on (ParticipantOptions::security)

  // Why an endpoint may not have been created, for its error: "" or, with security on, that
  // the permissions may not grant it.
  std::string endpoint_hint(const char* what) const {
    return secured ? std::string(" (DDS Security: identity '") + name + "' may not be allowed to " +
                         what + " it; see the Fast DDS log above)"
                   : std::string();
  }

  // Returns the topic `topic_name` with type `type`, creating (and registering the type) on
  // first use; every acquire is matched by a release. Throws DdsError.
  fdds::Topic* acquire_topic(const std::string& topic_name, fdds::TypeSupport type);
  void release_topic(const std::string& topic_name);

  // A content-filtered view of `topic` with `filter` (RobotFilter); deleted with
  // participant->delete_contentfilteredtopic. Throws DdsError.
  fdds::ContentFilteredTopic* create_filtered_topic(fdds::Topic* topic, const RobotFilter& filter);

  ~Impl();

 private:
  struct TopicEntry {
    fdds::Topic* topic;
    int users;
  };
  std::mutex mutex_;
  std::map<std::string, TopicEntry> topics_;
  std::set<std::string> registered_types_;
  int filtered_topics_ = 0;

 public:
  // Registered on `participant` right after its creation, unregistered before its deletion.
  RobotFilterFactory robot_filters;
};

}  // namespace react::dds
