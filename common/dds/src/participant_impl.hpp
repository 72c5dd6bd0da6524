#pragma once

// Internal: the Fast DDS side of a Participant, shared by publishers and subscribers.

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/ContentFilteredTopic.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <map>
#include <mutex>
#include <set>
#include <string>

#include "react/dds/participant.hpp"
#include "robot_filter.hpp"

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
