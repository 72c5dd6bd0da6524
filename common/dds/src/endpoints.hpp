#pragma once

// Internal: the definitions of Publisher<Topic> and Subscriber<Topic>. Included only by
// instantiations.cpp, which instantiates them for every topic of topics.hpp.

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <cstring>
#include <fastdds/dds/core/status/StatusMask.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <map>
#include <mutex>
#include <set>
#include <string>
#include <utility>

#include "participant_impl.hpp"
#include "pubsub_types.hpp"
#include "react/dds/conversion.hpp"
#include "react/dds/fastdds_qos.hpp"
#include "react/dds/publisher.hpp"
#include "react/dds/subscriber.hpp"
#include "react/log/logging.hpp"

namespace react::dds {

namespace detail {

inline WriterId writer_id(const eprosima::fastrtps::rtps::InstanceHandle_t& handle) {
  WriterId id;
  for (std::size_t i = 0; i < id.size(); ++i) id[i] = handle.value[i];
  return id;
}

inline TimeNs steady_now() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

// Fast DDS's status counters mix signed and unsigned types; events use one of each.
template <class Count, class Change, class Total>
void emit(const std::function<void(const EndpointEvent&)>& callback, EventKind kind,
          std::string_view topic, std::vector<RobotId> robot_ids, Count count, Change change,
          Total total) {
  if (!callback) return;
  callback(EndpointEvent{kind, topic, std::move(robot_ids), static_cast<std::int32_t>(count),
                         static_cast<std::int32_t>(change), static_cast<std::uint32_t>(total)});
}

// The writer of our own samples, for the publisher's SequenceGate.
inline constexpr WriterId kSelf{};

// A reader's QoS: the topic's, without deadline and liveliness lease unless it watches writers.
inline TopicQos reader_topic_qos(const TopicQos& topic, bool watch_writers) {
  TopicQos qos = topic;
  if (!watch_writers) {
    qos.deadline.reset();
    qos.liveliness_lease.reset();
  }
  return qos;
}

}  // namespace detail

// ---------------------------------------------------------------------------------- Publisher

template <class Topic>
struct Publisher<Topic>::Impl final : public fdds::DataWriterListener {
  using Msg = MessageOf_t<Topic>;
  using InstanceHandle = eprosima::fastrtps::rtps::InstanceHandle_t;

  Participant::Impl& participant;
  Options options;
  const std::string topic_name{Topic::kName};
  fdds::Topic* topic = nullptr;
  fdds::DataWriter* writer = nullptr;

  // Two locks, never nested the other way round: write_mutex serialises publish() (it is held
  // while calling into Fast DDS, which takes the writer's own mutex); mutex guards what the
  // listener callbacks touch, and is never held while calling into Fast DDS. Fast DDS calls
  // the listeners holding the writer's mutex, so a listener taking write_mutex would deadlock.
  std::mutex write_mutex;
  Msg buffer;                                                 // guarded by write_mutex
  SequenceGate gate;                                          // guarded by write_mutex
  std::set<RobotId> registered_keys;                          // guarded by write_mutex
  log::RateLimiter write_failure_log{kNanosecondsPerSecond};  // guarded by write_mutex
  log::RateLimiter refusal_log{kNanosecondsPerSecond};        // guarded by write_mutex

  mutable std::mutex mutex;
  mutable std::condition_variable matched_changed;
  PublisherStatistics stats;                    // guarded by mutex
  std::map<InstanceHandle, RobotId> instances;  // guarded by mutex

  Impl(Participant& owner, Options opts) : participant(owner.impl()), options(std::move(opts)) {
    topic = participant.acquire_topic(topic_name,
                                      fdds::TypeSupport(new typename PubSubTypeOf<Topic>::type()));
    writer = participant.publisher->create_datawriter(topic, writer_qos(Topic::qos()), this,
                                                      fdds::StatusMask::all());
    if (writer == nullptr) {
      participant.release_topic(topic_name);
      throw DdsError("cannot create a DDS writer for " + topic_name +
                     participant.endpoint_hint("publish"));
    }
  }

  ~Impl() override {
    writer->set_listener(nullptr);
    participant.publisher->delete_datawriter(writer);
    participant.release_topic(topic_name);
  }

  std::optional<Rejection> publish(const Sample& sample) {
    std::lock_guard write_lock(write_mutex);
    to_msg(sample, buffer);
    std::optional<Rejection> rejection = check(buffer, options.roster);
    if (!rejection && !gate.accept(Topic::key(sample), detail::kSelf, Topic::sequence(sample))) {
      rejection = Rejection{RejectReason::kOutOfOrder,
                            "sequence " + std::to_string(Topic::sequence(sample)) +
                                " is not above the last one written, " +
                                std::to_string(gate.last(Topic::key(sample)).value_or(0))};
    }
    if (rejection) {
      {
        std::lock_guard lock(mutex);
        ++stats.refused.by_reason[static_cast<std::size_t>(rejection->reason)];
      }
      if (auto suppressed = refusal_log.allow(detail::steady_now())) {
        spdlog::error("{}: refused to write an invalid sample ({}): {} ({} more suppressed)",
                      topic_name, to_string(rejection->reason), rejection->detail, *suppressed);
      }
      return rejection;
    }
    if constexpr (Topic::kKeyed) {
      // Remember which instance is which robot, to name it in deadline events.
      if (registered_keys.insert(Topic::key(sample)).second) {
        const InstanceHandle handle = writer->register_instance(&buffer);
        if (handle != eprosima::fastrtps::rtps::c_InstanceHandle_Unknown) {
          std::lock_guard lock(mutex);
          instances.emplace(handle, Topic::key(sample));
        }
      }
    }
    const bool written = writer->write(&buffer);
    {
      std::lock_guard lock(mutex);
      ++(written ? stats.published : stats.write_failures);
    }
    if (!written) {
      if (auto suppressed = write_failure_log.allow(detail::steady_now())) {
        spdlog::warn("{}: DDS write failed ({} similar failures suppressed)", topic_name,
                     *suppressed);
      }
    }
    return std::nullopt;
  }

  void on_publication_matched(fdds::DataWriter*,
                              const fdds::PublicationMatchedStatus& status) override {
    {
      std::lock_guard lock(mutex);
      stats.matched_readers = status.current_count;
    }
    matched_changed.notify_all();
    detail::emit(options.on_event, EventKind::kMatched, Topic::kName, {}, status.current_count,
                 status.current_count_change, static_cast<std::uint32_t>(status.total_count));
  }

  void on_offered_deadline_missed(fdds::DataWriter*,
                                  const fdds::OfferedDeadlineMissedStatus& status) override {
    std::vector<RobotId> robots;
    {
      std::lock_guard lock(mutex);
      stats.deadline_missed = status.total_count;
      if (auto it = instances.find(status.last_instance_handle); it != instances.end()) {
        robots.push_back(it->second);
      }
    }
    detail::emit(options.on_event, EventKind::kDeadlineMissed, Topic::kName, std::move(robots), 0,
                 status.total_count_change, status.total_count);
  }

  void on_liveliness_lost(fdds::DataWriter*, const fdds::LivelinessLostStatus& status) override {
    {
      std::lock_guard lock(mutex);
      stats.liveliness_lost = status.total_count;
    }
    detail::emit(options.on_event, EventKind::kLivelinessLost, Topic::kName, {}, 0,
                 status.total_count_change, status.total_count);
  }

  void on_offered_incompatible_qos(fdds::DataWriter*,
                                   const fdds::OfferedIncompatibleQosStatus& status) override {
    spdlog::warn("{}: a reader requested an incompatible QoS (policy id {})", topic_name,
                 status.last_policy_id);
    detail::emit(options.on_event, EventKind::kIncompatibleQos, Topic::kName, {}, 0,
                 status.total_count_change, status.total_count);
  }
};

template <class Topic>
Publisher<Topic>::Publisher(Participant& participant, Options options)
    : impl_(std::make_unique<Impl>(participant, std::move(options))) {}

template <class Topic>
Publisher<Topic>::~Publisher() = default;

template <class Topic>
std::optional<Rejection> Publisher<Topic>::publish(const Sample& sample) {
  return impl_->publish(sample);
}

template <class Topic>
bool Publisher<Topic>::wait_for_readers(int count, std::chrono::milliseconds timeout) const {
  std::unique_lock lock(impl_->mutex);
  return impl_->matched_changed.wait_for(lock, timeout,
                                         [&] { return impl_->stats.matched_readers >= count; });
}

template <class Topic>
PublisherStatistics Publisher<Topic>::statistics() const {
  std::lock_guard lock(impl_->mutex);
  return impl_->stats;
}

// --------------------------------------------------------------------------------- Subscriber

template <class Topic>
struct Subscriber<Topic>::Impl final : public fdds::DataReaderListener {
  using Msg = MessageOf_t<Topic>;
  using InstanceHandle = eprosima::fastrtps::rtps::InstanceHandle_t;

  Participant::Impl& participant;
  Options options;
  const std::string topic_name{Topic::kName};
  fdds::Topic* topic = nullptr;
  fdds::ContentFilteredTopic* filtered = nullptr;  // with options.filter
  fdds::DataReader* reader = nullptr;

  // Taking samples: only on the listener thread, serialised by take_mutex.
  std::mutex take_mutex;
  Msg buffer;
  Sample scratch;
  SequenceGate gate;
  std::array<log::RateLimiter, kRejectReasonCount> rejection_logs;

  // Shared with readers of the cache and statistics.
  mutable std::mutex mutex;
  mutable std::condition_variable matched_changed;
  std::map<RobotId, Sample> cache;
  SubscriberStatistics stats;
  std::map<InstanceHandle, RobotId> instances;              // reader instance -> key
  std::map<InstanceHandle, std::set<RobotId>> writer_keys;  // writer -> keys it wrote

  // One limiter per reason, all with the same interval (RateLimiter has no default state).
  template <std::size_t... I>
  static std::array<log::RateLimiter, sizeof...(I)> make_limiters(TimeNs interval,
                                                                  std::index_sequence<I...>) {
    return {((void)I, log::RateLimiter(interval))...};
  }

  Impl(Participant& owner, Options opts)
      : participant(owner.impl()),
        options(std::move(opts)),
        rejection_logs(make_limiters(options.rejection_log_interval,
                                     std::make_index_sequence<kRejectReasonCount>())) {
    topic = participant.acquire_topic(topic_name,
                                      fdds::TypeSupport(new typename PubSubTypeOf<Topic>::type()));
    fdds::TopicDescription* description = topic;
    if (options.filter) {
      try {
        if (!Topic::kKeyed) throw DdsError(topic_name + ": a RobotFilter needs a per-robot topic");
        filtered = participant.create_filtered_topic(topic, *options.filter);
      } catch (...) {
        participant.release_topic(topic_name);
        throw;
      }
      description = filtered;
    }
    reader = participant.subscriber->create_datareader(
        description, reader_qos(detail::reader_topic_qos(Topic::qos(), options.watch_writers)),
        this, fdds::StatusMask::all());
    if (reader == nullptr) {
      if (filtered != nullptr) participant.participant->delete_contentfilteredtopic(filtered);
      participant.release_topic(topic_name);
      throw DdsError("cannot create a DDS reader for " + topic_name +
                     participant.endpoint_hint("subscribe to"));
    }
  }

  ~Impl() override {
    // No new callbacks after this; delete_datareader waits for one that is running (it holds
    // the reader's mutex). Taking take_mutex here would deadlock against such a callback.
    reader->set_listener(nullptr);
    participant.subscriber->delete_datareader(reader);
    if (filtered != nullptr) participant.participant->delete_contentfilteredtopic(filtered);
    participant.release_topic(topic_name);
  }

  void reject(const Rejection& rejection) {
    {
      std::lock_guard lock(mutex);
      ++stats.rejected.by_reason[static_cast<std::size_t>(rejection.reason)];
    }
    auto& limiter = rejection_logs[static_cast<std::size_t>(rejection.reason)];
    if (auto suppressed = limiter.allow(detail::steady_now())) {
      spdlog::warn("{}: rejected a sample ({}): {}{}", topic_name, to_string(rejection.reason),
                   rejection.detail,
                   *suppressed > 0 ? " (" + std::to_string(*suppressed) + " more suppressed)"
                                   : std::string());
    }
  }

  void on_data_available(fdds::DataReader* r) override {
    std::lock_guard take_lock(take_mutex);
    fdds::SampleInfo info;
    while (r->take_next_sample(&buffer, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;  // instance state changes: see liveliness and matching
      std::optional<Rejection> rejection = convert_checked(buffer, options.roster, scratch);
      const RobotId key = Topic::key(scratch);
      if (!rejection && Topic::kKeyed && participant.secured) {
        rejection = check_writer_identity(info, key);
      }
      if (!rejection &&
          !gate.accept(key, detail::writer_id(info.publication_handle), Topic::sequence(scratch))) {
        rejection = Rejection{RejectReason::kOutOfOrder,
                              "sequence " + std::to_string(Topic::sequence(scratch)) + " of key " +
                                  std::to_string(key) + " after " +
                                  std::to_string(gate.last(key).value_or(0))};
      }
      if (rejection) {
        reject(*rejection);
        continue;
      }
      {
        std::lock_guard lock(mutex);
        cache[key] = scratch;
        ++stats.accepted;
        instances.emplace(info.instance_handle, key);
        writer_keys[info.publication_handle].insert(key);
      }
      if (options.on_sample) options.on_sample(scratch);
    }
  }

  // With DDS Security an agent's identity may write only its own robot's samples.
  std::optional<Rejection> check_writer_identity(const fdds::SampleInfo& info, RobotId key) const {
    Identities::Prefix prefix{};
    std::copy_n(info.sample_identity.writer_guid().guidPrefix.value, prefix.size(), prefix.begin());
    const std::string identity = participant.discovery.identities.of(prefix);
    const std::optional<RobotId> robot = robot_of_identity(identity);
    if (!robot || *robot == key) return std::nullopt;
    return Rejection{RejectReason::kOtherRobotsIdentity,
                     "robot " + std::to_string(key) + " written by identity " + identity};
  }

  void on_subscription_matched(fdds::DataReader*,
                               const fdds::SubscriptionMatchedStatus& status) override {
    {
      std::lock_guard lock(mutex);
      stats.matched_writers = status.current_count;
    }
    matched_changed.notify_all();
    detail::emit(options.on_event, EventKind::kMatched, Topic::kName, {}, status.current_count,
                 status.current_count_change, static_cast<std::uint32_t>(status.total_count));
  }

  void on_requested_deadline_missed(fdds::DataReader*,
                                    const fdds::RequestedDeadlineMissedStatus& status) override {
    std::vector<RobotId> robots;
    {
      std::lock_guard lock(mutex);
      stats.deadline_missed = status.total_count;
      if (auto it = instances.find(status.last_instance_handle); it != instances.end()) {
        robots.push_back(it->second);
      }
    }
    detail::emit(options.on_event, EventKind::kDeadlineMissed, Topic::kName, std::move(robots), 0,
                 status.total_count_change, status.total_count);
  }

  void on_liveliness_changed(fdds::DataReader*,
                             const fdds::LivelinessChangedStatus& status) override {
    std::vector<RobotId> robots;
    std::int32_t alive = 0;
    {
      std::lock_guard lock(mutex);
      // Fast DDS 2.9 can report a writer lost that it never counted alive (seen under load:
      // alive_count -1); the count of alive writers cannot be negative.
      alive = std::max(status.alive_count, 0);
      stats.alive_writers = alive;
      if (auto it = writer_keys.find(status.last_publication_handle); it != writer_keys.end()) {
        robots.assign(it->second.begin(), it->second.end());
      }
    }
    detail::emit(options.on_event, EventKind::kLivelinessChanged, Topic::kName, std::move(robots),
                 alive, status.alive_count_change, 0);
  }

  void on_sample_lost(fdds::DataReader*, const fdds::SampleLostStatus& status) override {
    {
      std::lock_guard lock(mutex);
      stats.samples_lost = static_cast<std::uint32_t>(status.total_count);
    }
    detail::emit(options.on_event, EventKind::kSampleLost, Topic::kName, {}, 0,
                 status.total_count_change, static_cast<std::uint32_t>(status.total_count));
  }

  void on_requested_incompatible_qos(fdds::DataReader*,
                                     const fdds::RequestedIncompatibleQosStatus& status) override {
    spdlog::warn("{}: a writer offers an incompatible QoS (policy id {})", topic_name,
                 status.last_policy_id);
    detail::emit(options.on_event, EventKind::kIncompatibleQos, Topic::kName, {}, 0,
                 status.total_count_change, status.total_count);
  }
};

template <class Topic>
Subscriber<Topic>::Subscriber(Participant& participant, Options options)
    : impl_(std::make_unique<Impl>(participant, std::move(options))) {}

template <class Topic>
Subscriber<Topic>::~Subscriber() = default;

template <class Topic>
std::optional<typename Subscriber<Topic>::Sample> Subscriber<Topic>::latest(RobotId key) const {
  std::lock_guard lock(impl_->mutex);
  auto it = impl_->cache.find(key);
  if (it == impl_->cache.end()) return std::nullopt;
  return it->second;
}

template <class Topic>
bool Subscriber<Topic>::latest(RobotId key, Sample& out) const {
  std::lock_guard lock(impl_->mutex);
  auto it = impl_->cache.find(key);
  if (it == impl_->cache.end()) return false;
  out = it->second;
  return true;
}

template <class Topic>
std::vector<typename Subscriber<Topic>::Sample> Subscriber<Topic>::latest_per_key() const {
  std::lock_guard lock(impl_->mutex);
  std::vector<Sample> out;
  out.reserve(impl_->cache.size());
  for (const auto& [key, sample] : impl_->cache) out.push_back(sample);
  return out;
}

template <class Topic>
void Subscriber<Topic>::latest_per_key(std::vector<Sample>& out) const {
  std::lock_guard lock(impl_->mutex);
  out.resize(impl_->cache.size());
  std::size_t i = 0;
  for (const auto& [key, sample] : impl_->cache) out[i++] = sample;  // reuses out's storage
}

template <class Topic>
SubscriberStatistics Subscriber<Topic>::statistics() const {
  std::lock_guard lock(impl_->mutex);
  return impl_->stats;
}

template <class Topic>
bool Subscriber<Topic>::wait_for_writers(int count, std::chrono::milliseconds timeout) const {
  std::unique_lock lock(impl_->mutex);
  return impl_->matched_changed.wait_for(lock, timeout,
                                         [&] { return impl_->stats.matched_writers >= count; });
}

}  // namespace react::dds
