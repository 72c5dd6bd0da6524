#include <fastdds/rtps/transport/SocketTransportDescriptor.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <charconv>
#include <cstdlib>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <filesystem>
#include <fstream>
#include <mutex>

#include "participant_impl.hpp"

namespace react::dds {

namespace {

constexpr int kMaxDomainId = 232;  // the highest id the RTPS port mapping allows

// Fast DDS keeps XML profiles in one process-wide registry where a second file cannot redefine
// a profile name. Both shipped files define "react_participant", so a process loads one
// profiles file only; asking for another is an error instead of silently using the first.
void load_profiles_file_once(eprosima::fastdds::dds::DomainParticipantFactory& factory,
                             const std::string& file) {
  static std::mutex mutex;
  static std::string loaded;  // canonical path of the file this process loaded
  std::lock_guard lock(mutex);
  const std::string canonical = std::filesystem::canonical(file).string();
  if (loaded == canonical) return;
  if (!loaded.empty()) {
    throw DdsError("dds.profiles_file: " + file + ": this process already loaded " + loaded +
                   " (one Fast DDS profiles file per process)");
  }
  if (factory.load_XML_profiles_file(canonical) != ReturnCode_t::RETCODE_OK) {
    throw DdsError("dds.profiles_file: " + file +
                   ": not a valid Fast DDS XML profiles file (see the Fast DDS log above)");
  }
  loaded = canonical;
}

// The largest socket receive buffer `qos` asks for: the built-in transports'
// (listen_socket_buffer_size) or a user transport's (receiveBufferSize); 0 = the kernel's default.
std::uint64_t requested_receive_buffer(const fdds::DomainParticipantQos& qos) {
  std::uint64_t requested = qos.transport().listen_socket_buffer_size;
  for (const auto& descriptor : qos.transport().user_transports) {
    if (const auto* socket =
            dynamic_cast<const eprosima::fastdds::rtps::SocketTransportDescriptor*>(
                descriptor.get())) {
      requested = std::max<std::uint64_t>(requested, socket->receiveBufferSize);
    }
  }
  return requested;
}

long long read_rmem_max() {
  long long value = -1;
  std::ifstream in("/proc/sys/net/core/rmem_max");
  if (!(in >> value)) return -1;
  return value;
}

namespace rtps = eprosima::fastrtps::rtps;

Guid to_guid(const rtps::GUID_t& guid) {
  Guid out{};
  std::copy_n(guid.guidPrefix.value, rtps::GuidPrefix_t::size, out.begin());
  std::copy_n(guid.entityId.value, rtps::EntityId_t::size, out.begin() + rtps::GuidPrefix_t::size);
  return out;
}

// Forgets what a remote endpoint announced of its type beyond its name. Fast DDS 2.9 calls the
// listener with the proxy data it keeps (a const reference to a non-const object, under its
// discovery lock) and only then builds a dynamic type from a complete TypeObject in it
// (PDP::check_and_notify_type_discovery); an empty one it skips, and matching falls back to the
// type name. Test: FastDdsTypeObjects.AnnouncingThemDoesNotCrashReactParticipants (tests/interop).
template <class ProxyData>
void forget_type_description(const ProxyData& announced) {
  auto& data = const_cast<ProxyData&>(announced);
  if (data.has_type()) data.type(fdds::TypeObjectV1());
  if (data.has_type_id()) data.type_id(fdds::TypeIdV1());
  if (data.has_type_information()) data.type_information(fdds::xtypes::TypeInformation());
}

// The DDS Security plugins' properties (DDS Security 1.1, Fast DDS's builtin plugins) on `qos`.
void enable_security(const SecurityFiles& files, fdds::DomainParticipantQos& qos) {
  const std::pair<const char*, const std::string*> named[] = {
      {"identity_ca", &files.identity_ca}, {"identity_certificate", &files.identity_certificate},
      {"private_key", &files.private_key}, {"permissions_ca", &files.permissions_ca},
      {"governance", &files.governance},   {"permissions", &files.permissions}};
  for (const auto& [what, file] : named) {
    if (!std::filesystem::is_regular_file(*file)) {
      throw DdsError("dds.security: " + std::string(what) + " " + *file +
                     ": no such file (deploy/security/make_security.sh makes them)");
    }
  }
  const auto uri = [](const std::string& file) {
    return "file://" + std::filesystem::absolute(file).string();
  };
  auto& properties = qos.properties().properties();
  const auto set = [&properties](std::string name, std::string value) {
    properties.emplace_back(std::move(name), std::move(value));
  };
  set("dds.sec.auth.plugin", "builtin.PKI-DH");
  set("dds.sec.auth.builtin.PKI-DH.identity_ca", uri(files.identity_ca));
  set("dds.sec.auth.builtin.PKI-DH.identity_certificate", uri(files.identity_certificate));
  set("dds.sec.auth.builtin.PKI-DH.private_key", uri(files.private_key));
  set("dds.sec.access.plugin", "builtin.Access-Permissions");
  set("dds.sec.access.builtin.Access-Permissions.permissions_ca", uri(files.permissions_ca));
  set("dds.sec.access.builtin.Access-Permissions.governance", uri(files.governance));
  set("dds.sec.access.builtin.Access-Permissions.permissions", uri(files.permissions));
  set("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
}

}  // namespace

// The CN of the subject name in the participant's identity token ("dds.cert.sn" of its
// certificate, "/O=REACT fleet/CN=agent3" or "CN=agent3,O=REACT fleet"), "" without one. Fast
// DDS reports a participant with security on once its authentication (PKI-DH) has succeeded.
std::string identity_of(const rtps::ParticipantProxyData& data) {
  for (const rtps::Property& property : data.identity_token_.properties()) {
    if (property.name() != "dds.cert.sn") continue;
    const std::string& subject = property.value();
    for (std::size_t at = subject.find("CN="); at != std::string::npos;
         at = subject.find("CN=", at + 3)) {
      if (at != 0 && subject[at - 1] != '/' && subject[at - 1] != ',' && subject[at - 1] != ' ') {
        continue;
      }
      const std::size_t begin = at + 3;
      const std::size_t end = subject.find_first_of("/,", begin);
      return subject.substr(begin, end == std::string::npos ? std::string::npos : end - begin);
    }
  }
  return "";
}

void DiscoveryListener::on_participant_discovery(fdds::DomainParticipant* /*participant*/,
                                                 rtps::ParticipantDiscoveryInfo&& info) {
  Identities::Prefix prefix{};
  std::copy_n(info.info.m_guid.guidPrefix.value, prefix.size(), prefix.begin());
  if (info.status == rtps::ParticipantDiscoveryInfo::DISCOVERED_PARTICIPANT ||
      info.status == rtps::ParticipantDiscoveryInfo::CHANGED_QOS_PARTICIPANT) {
    if (std::string identity = identity_of(info.info); !identity.empty()) {
      identities.set(prefix, std::move(identity));
    }
  } else {
    identities.erase(prefix);
  }
  if (!on_discovery_) return;
  DiscoveryEvent event;
  switch (info.status) {
    case rtps::ParticipantDiscoveryInfo::DISCOVERED_PARTICIPANT:
    case rtps::ParticipantDiscoveryInfo::CHANGED_QOS_PARTICIPANT:
      event.kind = DiscoveryEvent::Kind::kParticipantSeen;
      break;
    case rtps::ParticipantDiscoveryInfo::REMOVED_PARTICIPANT:
    case rtps::ParticipantDiscoveryInfo::DROPPED_PARTICIPANT:
      event.kind = DiscoveryEvent::Kind::kParticipantGone;
      break;
  }
  event.guid = to_guid(info.info.m_guid);
  event.name = info.info.m_participantName.to_string();
  on_discovery_(event);
}

void DiscoveryListener::on_publisher_discovery(fdds::DomainParticipant* /*participant*/,
                                               rtps::WriterDiscoveryInfo&& info) {
  report_endpoint(info.info, info.status == rtps::WriterDiscoveryInfo::REMOVED_WRITER
                                 ? DiscoveryEvent::Kind::kWriterGone
                                 : DiscoveryEvent::Kind::kWriterSeen);
}

void DiscoveryListener::on_subscriber_discovery(fdds::DomainParticipant* /*participant*/,
                                                rtps::ReaderDiscoveryInfo&& info) {
  report_endpoint(info.info, info.status == rtps::ReaderDiscoveryInfo::REMOVED_READER
                                 ? DiscoveryEvent::Kind::kReaderGone
                                 : DiscoveryEvent::Kind::kReaderSeen);
}

template <class ProxyData>
void DiscoveryListener::report_endpoint(const ProxyData& data, DiscoveryEvent::Kind kind) {
  forget_type_description(data);
  if (!on_discovery_) return;
  DiscoveryEvent event;
  event.kind = kind;
  event.guid = to_guid(data.guid());
  event.topic = data.topicName().to_string();
  event.type = data.typeName().to_string();
  on_discovery_(event);
}

std::optional<std::string> receive_buffer_warning(std::uint64_t requested, long long rmem_max) {
  if (requested == 0 || rmem_max < 0 || static_cast<std::uint64_t>(rmem_max) >= requested) {
    return std::nullopt;
  }
  return "the DDS profile asks for " + std::to_string(requested) +
         "-byte socket receive buffers, but net.core.rmem_max is " + std::to_string(rmem_max) +
         ": the kernel grants that, and bursts may be dropped (sysctl -w net.core.rmem_max=" +
         std::to_string(requested) + ")";
}

int resolve_domain_id(std::optional<int> configured, const char* environment) {
  if (configured) {
    if (*configured < 0 || *configured > kMaxDomainId) {
      throw DdsError("dds.domain_id: must be in 0..232, got " + std::to_string(*configured));
    }
    return *configured;
  }
  if (environment == nullptr || *environment == '\0') return 0;
  const std::string_view text(environment);
  int value = -1;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc() || end != text.data() + text.size() || value < 0 ||
      value > kMaxDomainId) {
    throw DdsError("REACT_DOMAIN_ID: must be an integer in 0..232, got '" + std::string(text) +
                   "'");
  }
  return value;
}

fdds::Topic* Participant::Impl::acquire_topic(const std::string& topic_name,
                                              fdds::TypeSupport type) {
  std::lock_guard lock(mutex_);
  if (auto it = topics_.find(topic_name); it != topics_.end()) {
    ++it->second.users;
    return it->second.topic;
  }
  const std::string type_name = type.get_type_name();
  if (registered_types_.count(type_name) == 0) {
    if (type.register_type(participant) != ReturnCode_t::RETCODE_OK) {
      throw DdsError("cannot register type " + type_name);
    }
    registered_types_.insert(type_name);
  }
  fdds::Topic* topic = participant->create_topic(topic_name, type_name, fdds::TOPIC_QOS_DEFAULT);
  if (topic == nullptr) throw DdsError("cannot create topic " + topic_name);
  topics_.emplace(topic_name, TopicEntry{topic, 1});
  return topic;
}

void Participant::Impl::release_topic(const std::string& topic_name) {
  std::lock_guard lock(mutex_);
  auto it = topics_.find(topic_name);
  if (it == topics_.end() || --it->second.users > 0) return;
  participant->delete_topic(it->second.topic);
  topics_.erase(it);
}

fdds::ContentFilteredTopic* Participant::Impl::create_filtered_topic(fdds::Topic* topic,
                                                                     const RobotFilter& filter) {
  std::string filtered_name;
  {
    std::lock_guard lock(mutex_);
    filtered_name = topic->get_name() + "/filtered_" + std::to_string(++filtered_topics_);
  }
  fdds::ContentFilteredTopic* filtered = participant->create_contentfilteredtopic(
      filtered_name, topic, kRobotFilterExpression,
      {std::to_string(filter.robot), std::to_string(filter.others_period)}, kRobotFilterClass);
  if (filtered == nullptr) {
    throw DdsError("cannot create the content filtered topic " + filtered_name);
  }
  return filtered;
}

Participant::Impl::~Impl() {
  if (participant == nullptr) return;
  if (!topics_.empty()) {
    // A publisher or subscriber still refers to this participant: going on would leave it
    // with dangling Fast DDS entities (use after free). This is a programming error.
    spdlog::critical(
        "dds: participant '{}' destroyed while {} topic(s) still have publishers "
        "or subscribers; destroy those first",
        name, topics_.size());
    std::abort();
  }
  participant->delete_contained_entities();
  participant->unregister_content_filter_factory(kRobotFilterClass);
  fdds::DomainParticipantFactory::get_instance()->delete_participant(participant);
}

Participant::Participant(const ParticipantOptions& options, DiscoveryCallback on_discovery)
    : impl_(std::make_unique<Impl>(std::move(on_discovery))) {
  fdds::DomainParticipantFactory* factory = fdds::DomainParticipantFactory::get_instance();
  // Loads FASTRTPS_DEFAULT_PROFILES_FILE (or DEFAULT_FASTRTPS_PROFILES.xml) if present.
  factory->load_profiles();

  fdds::DomainParticipantQos qos = fdds::PARTICIPANT_QOS_DEFAULT;
  if (!options.profiles_file.empty()) {
    const std::string& file = options.profiles_file;
    if (!std::filesystem::is_regular_file(file)) {
      throw DdsError("dds.profiles_file: " + file + ": no such file");
    }
    load_profiles_file_once(*factory, file);
    if (factory->get_participant_qos_from_profile(options.profile, qos) !=
        ReturnCode_t::RETCODE_OK) {
      throw DdsError("dds.profiles_file: " + file + ": has no participant profile '" +
                     options.profile + "'");
    }
    impl_->profile_used = options.profile;
  } else if (!options.profile.empty() && factory->get_participant_qos_from_profile(
                                             options.profile, qos) == ReturnCode_t::RETCODE_OK) {
    impl_->profile_used = options.profile;
  }

  if (options.security) enable_security(*options.security, qos);

  impl_->domain_id = resolve_domain_id(options.domain_id, std::getenv("REACT_DOMAIN_ID"));
  impl_->name = options.name;
  impl_->secured = options.security.has_value();
  qos.name(options.name);

  if (const auto warning = receive_buffer_warning(requested_receive_buffer(qos), read_rmem_max())) {
    spdlog::warn("dds: participant '{}': {}", options.name, *warning);
  }
  impl_->participant = factory->create_participant(impl_->domain_id, qos, &impl_->discovery,
                                                   fdds::StatusMask::none());
  if (impl_->participant == nullptr) {
    throw DdsError("cannot create DDS participant '" + options.name + "' on domain " +
                   std::to_string(impl_->domain_id) +
                   (options.security ? " with DDS Security (see the Fast DDS log above: a "
                                       "certificate, key or signed document that does not match "
                                       "the CA, or expired permissions)"
                                     : ""));
  }
  if (impl_->participant->register_content_filter_factory(
          kRobotFilterClass, &impl_->robot_filters) != ReturnCode_t::RETCODE_OK) {
    throw DdsError("cannot register the content filter class " + std::string(kRobotFilterClass));
  }
  impl_->publisher = impl_->participant->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  impl_->subscriber = impl_->participant->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  if (impl_->publisher == nullptr || impl_->subscriber == nullptr) {
    throw DdsError("cannot create DDS publisher/subscriber for participant '" + options.name + "'");
  }
  spdlog::debug(
      "dds: participant '{}' on domain {} ({})", options.name, impl_->domain_id,
      impl_->profile_used.empty() ? "Fast DDS defaults" : "profile " + impl_->profile_used);
}

Participant::~Participant() = default;

int Participant::domain_id() const { return impl_->domain_id; }
const std::string& Participant::name() const { return impl_->name; }
const std::string& Participant::profile_used() const { return impl_->profile_used; }

}  // namespace react::dds
