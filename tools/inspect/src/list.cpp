#include <iomanip>
#include <mutex>
#include <ostream>

#include "react/inspect/commands.hpp"
#include "react/inspect/topic_graph.hpp"

namespace react::inspect {
namespace {

using Clock = std::chrono::steady_clock;

// A participant that only listens to discovery: it creates no endpoints, so it never appears
// in what it lists. Discovery events arrive on Fast DDS's thread, hence the lock.
class DiscoveryProbe {
 public:
  explicit DiscoveryProbe(const dds::ParticipantOptions& options)
      : participant_(options, [this](const dds::DiscoveryEvent& event) {
          std::lock_guard lock(mutex_);
          graph_.apply(event);
        }) {}

  int domain_id() const { return participant_.domain_id(); }
  TopicGraph snapshot() const {
    std::lock_guard lock(mutex_);
    return graph_;
  }

 private:
  mutable std::mutex mutex_;
  TopicGraph graph_;
  dds::Participant participant_;  // last: its callbacks end before the graph goes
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
