#include "react/inspect/topic_graph.hpp"

#include <algorithm>
#include <cstdio>
#include <sstream>

#include "react/inspect/topics.hpp"

namespace react::inspect {

TopicGraph::Prefix TopicGraph::prefix_of(const Guid& guid) {
  Prefix prefix;
  std::copy_n(guid.begin(), prefix.size(), prefix.begin());
  return prefix;
}

std::string TopicGraph::participant_name(const Prefix& prefix) const {
  if (auto it = participants_.find(prefix); it != participants_.end() && !it->second.empty()) {
    return it->second;
  }
  Guid guid{};
  std::copy(prefix.begin(), prefix.end(), guid.begin());
  return format_prefix(guid);
}

void TopicGraph::apply(const dds::DiscoveryEvent& event) {
  using Kind = dds::DiscoveryEvent::Kind;
  switch (event.kind) {
    case Kind::kParticipantSeen:
      participant_seen(event.guid, event.name);
      break;
    case Kind::kParticipantGone:
      participant_gone(event.guid);
      break;
    case Kind::kWriterSeen:
      endpoint_seen(event.guid, EndpointKind::kWriter, event.topic, event.type);
      break;
    case Kind::kReaderSeen:
      endpoint_seen(event.guid, EndpointKind::kReader, event.topic, event.type);
      break;
    case Kind::kWriterGone:
    case Kind::kReaderGone:
      endpoint_gone(event.guid);
      break;
  }
}

void TopicGraph::participant_seen(const Guid& guid, std::string name) {
  participants_[prefix_of(guid)] = std::move(name);
}

void TopicGraph::participant_gone(const Guid& guid) {
  const Prefix prefix = prefix_of(guid);
  participants_.erase(prefix);
  std::erase_if(endpoints_, [&](const auto& entry) { return prefix_of(entry.first) == prefix; });
}

void TopicGraph::endpoint_seen(const Guid& guid, EndpointKind kind, std::string topic,
                               std::string type) {
  endpoints_[guid] = Endpoint{kind, std::move(topic), std::move(type)};
}

void TopicGraph::endpoint_gone(const Guid& guid) { endpoints_.erase(guid); }

std::vector<TopicSummary> TopicGraph::topics() const {
  std::map<std::string, TopicSummary> by_name;
  for (const auto& [guid, endpoint] : endpoints_) {
    TopicSummary& topic = by_name[endpoint.topic];
    topic.name = endpoint.topic;
    topic.types.insert(endpoint.type);
    const std::string participant = participant_name(prefix_of(guid));
    if (endpoint.kind == EndpointKind::kWriter) {
      ++topic.writers;
      ++topic.writer_participants[participant];
    } else {
      ++topic.readers;
      ++topic.reader_participants[participant];
    }
  }
  std::vector<TopicSummary> topics;
  topics.reserve(by_name.size());
  for (auto& entry : by_name) topics.push_back(std::move(entry.second));
  return topics;
}

std::map<std::string, std::size_t> TopicGraph::participant_names() const {
  std::map<std::string, std::size_t> names;
  for (const auto& entry : participants_) ++names[participant_name(entry.first)];
  return names;
}

std::string format_prefix(const Guid& guid) {
  std::string text;
  for (std::size_t i = 0; i < 12; ++i) {
    char byte[4];
    std::snprintf(byte, sizeof byte, "%02x", guid[i]);
    if (i > 0) text += '.';
    text += byte;
  }
  return text;
}

namespace {

std::string plural(std::size_t count, const char* noun) {
  return std::to_string(count) + " " + noun + (count == 1 ? "" : "s");
}

void write_names(std::ostream& out, const std::map<std::string, std::size_t>& participants) {
  bool first = true;
  for (const auto& [name, count] : participants) {
    out << (first ? "" : ", ") << name;
    if (count > 1) out << " (x" << count << ")";
    first = false;
  }
}

void write_participants(std::ostream& out, const char* label,
                        const std::map<std::string, std::size_t>& participants) {
  if (participants.empty()) return;
  out << "\n  " << label << ": ";
  write_names(out, participants);
}

}  // namespace

std::string format_topics(const std::vector<TopicSummary>& topics) {
  std::ostringstream out;
  for (const TopicSummary& topic : topics) {
    if (&topic != &topics.front()) out << '\n';
    out << topic.name << " [";
    bool first = true;
    for (const std::string& type : topic.types) {
      out << (first ? "" : " | ") << type;
      first = false;
    }
    out << "] " << plural(topic.writers, "writer") << ", " << plural(topic.readers, "reader");
    if (topic.types.size() > 1) out << " (type names differ: these endpoints do not match)";
    if (const std::optional<std::string_view> react_type = react_type_name(topic.name)) {
      if (topic.types.size() != 1 || *topic.types.begin() != *react_type) {
        out << " (react's type is " << *react_type
            << ": the others do not match the fleet's endpoints)";
      }
    } else {
      out << " (not a react topic)";
    }
    write_participants(out, "writers", topic.writer_participants);
    write_participants(out, "readers", topic.reader_participants);
  }
  return out.str();
}

std::string format_participants(const std::map<std::string, std::size_t>& names) {
  if (names.empty()) return {};
  std::ostringstream out;
  out << "participants: ";
  write_names(out, names);
  return out.str();
}

}  // namespace react::inspect
