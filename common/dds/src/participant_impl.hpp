#pragma once

// Internal: the Fast DDS side of a Participant, shared by publishers and subscribers.

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <map>
#include <mutex>
#include <set>
#include <string>

#include "react/dds/participant.hpp"

namespace react::dds {

namespace fdds = eprosima::fastdds::dds;

struct Participant::Impl {
  fdds::DomainParticipant* participant = nullptr;
  fdds::Publisher* publisher = nullptr;
  fdds::Subscriber* subscriber = nullptr;
  int domain_id = 0;
  std::string name;
  std::string profile_used;

  // Returns the topic `topic_name` with type `type`, creating (and registering the type) on
  // first use; every acquire is matched by a release. Throws DdsError.
  fdds::Topic* acquire_topic(const std::string& topic_name, fdds::TypeSupport type);
  void release_topic(const std::string& topic_name);

  ~Impl();

 private:
  struct TopicEntry {
    fdds::Topic* topic;
    int users;
  };
  std::mutex mutex_;
  std::map<std::string, TopicEntry> topics_;
  std::set<std::string> registered_types_;
};

}  // namespace react::dds
