#include <algorithm>
#include <cstdlib>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <filesystem>
#include <iomanip>
#include <mutex>
#include <ostream>

#include "react/inspect/commands.hpp"
#include "react/inspect/topic_graph.hpp"

namespace react::inspect {
namespace {

namespace fdds = eprosima::fastdds::dds;
namespace rtps = eprosima::fastrtps::rtps;
using Clock = std::chrono::steady_clock;

Guid to_guid(const rtps::GUID_t& guid) {
  Guid out{};
  std::copy_n(guid.guidPrefix.value, rtps::GuidPrefix_t::size, out.begin());
  std::copy_n(guid.entityId.value, rtps::EntityId_t::size, out.begin() + rtps::GuidPrefix_t::size);
  return out;
}

// Feeds Fast DDS's discovery callbacks (called on its threads) into a TopicGraph. The
// ProxyData the callbacks receive is only valid during the call, so everything is copied.
class DiscoveryListener final : public fdds::DomainParticipantListener {
 public:
  void on_participant_discovery(fdds::DomainParticipant* /*participant*/,
                                rtps::ParticipantDiscoveryInfo&& info) override {
    std::lock_guard lock(mutex_);
    const Guid guid = to_guid(info.info.m_guid);
    switch (info.status) {
      case rtps::ParticipantDiscoveryInfo::DISCOVERED_PARTICIPANT:
      case rtps::ParticipantDiscoveryInfo::CHANGED_QOS_PARTICIPANT:
        graph_.participant_seen(guid, info.info.m_participantName.to_string());
        break;
      case rtps::ParticipantDiscoveryInfo::REMOVED_PARTICIPANT:
      case rtps::ParticipantDiscoveryInfo::DROPPED_PARTICIPANT:
        graph_.participant_gone(guid);
        break;
    }
  }

  void on_publisher_discovery(fdds::DomainParticipant* /*participant*/,
                              rtps::WriterDiscoveryInfo&& info) override {
    std::lock_guard lock(mutex_);
    const Guid guid = to_guid(info.info.guid());
    if (info.status == rtps::WriterDiscoveryInfo::REMOVED_WRITER) {
      graph_.endpoint_gone(guid);
    } else {
      graph_.endpoint_seen(guid, EndpointKind::kWriter, info.info.topicName().to_string(),
                           info.info.typeName().to_string());
    }
  }

  void on_subscriber_discovery(fdds::DomainParticipant* /*participant*/,
                               rtps::ReaderDiscoveryInfo&& info) override {
    std::lock_guard lock(mutex_);
    const Guid guid = to_guid(info.info.guid());
    if (info.status == rtps::ReaderDiscoveryInfo::REMOVED_READER) {
      graph_.endpoint_gone(guid);
    } else {
      graph_.endpoint_seen(guid, EndpointKind::kReader, info.info.topicName().to_string(),
                           info.info.typeName().to_string());
    }
  }

  TopicGraph snapshot() const {
    std::lock_guard lock(mutex_);
    return graph_;
  }

 private:
  mutable std::mutex mutex_;
  TopicGraph graph_;
};

// The participant QoS react::dds::Participant would use for `options` (same precedence: the
// configured profiles file, else a profile of the environment's file, else Fast DDS's
// defaults). react_dds builds its participants without a listener, and a listener set after
// creation would miss the first discoveries, so list builds its own.
fdds::DomainParticipantQos participant_qos(const dds::ParticipantOptions& options) {
  fdds::DomainParticipantFactory* factory = fdds::DomainParticipantFactory::get_instance();
  factory->load_profiles();  // FASTRTPS_DEFAULT_PROFILES_FILE or DEFAULT_FASTRTPS_PROFILES.xml
  fdds::DomainParticipantQos qos = fdds::PARTICIPANT_QOS_DEFAULT;
  if (!options.profiles_file.empty()) {
    const std::string& file = options.profiles_file;
    if (!std::filesystem::is_regular_file(file)) {
      throw dds::DdsError("dds.profiles_file: " + file + ": no such file");
    }
    if (factory->load_XML_profiles_file(std::filesystem::canonical(file).string()) !=
        ReturnCode_t::RETCODE_OK) {
      throw dds::DdsError("dds.profiles_file: " + file +
                          ": not a valid Fast DDS XML profiles file (see the Fast DDS log above)");
    }
    if (factory->get_participant_qos_from_profile(options.profile, qos) !=
        ReturnCode_t::RETCODE_OK) {
      throw dds::DdsError("dds.profiles_file: " + file + ": has no participant profile '" +
                          options.profile + "'");
    }
  } else if (!options.profile.empty()) {
    // A missing profile is fine here: Fast DDS's defaults apply.
    (void)factory->get_participant_qos_from_profile(options.profile, qos);
  }
  qos.name(options.name);
  return qos;
}

// A participant that only listens to discovery: it creates no endpoints, so it never
// appears in what it lists.
class DiscoveryProbe {
 public:
  explicit DiscoveryProbe(const dds::ParticipantOptions& options)
      : domain_id_(dds::resolve_domain_id(options.domain_id, std::getenv("REACT_DOMAIN_ID"))) {
    participant_ = fdds::DomainParticipantFactory::get_instance()->create_participant(
        domain_id_, participant_qos(options), &listener_);
    if (participant_ == nullptr) {
      throw dds::DdsError("cannot create DDS participant '" + options.name + "' on domain " +
                          std::to_string(domain_id_));
    }
  }
  ~DiscoveryProbe() {
    // Stops the callbacks before the listener they call goes away.
    fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
  }
  DiscoveryProbe(const DiscoveryProbe&) = delete;
  DiscoveryProbe& operator=(const DiscoveryProbe&) = delete;

  int domain_id() const { return domain_id_; }
  TopicGraph snapshot() const { return listener_.snapshot(); }

 private:
  int domain_id_;
  DiscoveryListener listener_;
  fdds::DomainParticipant* participant_ = nullptr;
};

}  // namespace

int run_list(const dds::ParticipantOptions& participant, const ListOptions& options,
             const StopRequested& stop, std::ostream& out, std::ostream& err) {
  const Clock::time_point start = Clock::now();
  TopicGraph graph;
  int domain_id = 0;
  {
    DiscoveryProbe probe(participant);
    domain_id = probe.domain_id();
    const Clock::time_point until = start + options.duration;
    bool stopped = false;
    // StopRequested may return early; wait out the rest.
    for (auto left = options.duration; !stopped && left.count() > 0;
         left = std::chrono::ceil<std::chrono::milliseconds>(until - Clock::now())) {
      stopped = stop(left);
    }
    graph = probe.snapshot();
  }
  const double listened_s = std::chrono::duration<double>(Clock::now() - start).count();
  const std::vector<TopicSummary> topics = graph.topics();
  out << "domain " << domain_id << ": " << topics.size()
      << (topics.size() == 1 ? " topic, " : " topics, ") << graph.participant_count()
      << (graph.participant_count() == 1 ? " other participant" : " other participants")
      << " after " << std::fixed << std::setprecision(1) << listened_s << " s\n";
  if (!topics.empty()) out << format_topics(topics) << '\n';
  if (graph.participant_count() > 0) out << format_participants(graph.participant_names()) << '\n';
  out.flush();
  if (topics.empty()) {
    err << "react_inspect: no topics found; check the domain id (--domain, REACT_DOMAIN_ID, "
           "dds.domain_id) and the transport profile (config/dds/udp_only.xml between "
           "containers)\n";
  }
  return out ? kExitOk : kExitFailure;
}

}  // namespace react::inspect
