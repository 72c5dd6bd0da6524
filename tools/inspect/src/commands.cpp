#include "react/inspect/commands.hpp"

#include <sstream>

#include "react/inspect/topics.hpp"

namespace react::inspect {

std::optional<std::string> check_topic(std::string_view topic, bool with_key) {
  if (!visit_topic(topic, []<class Topic>() {})) {
    return "unknown topic '" + std::string(topic) + "' (one of: " + topic_names() + ")";
  }
  if (with_key && !is_keyed_topic(topic)) {
    return "--key: " + std::string(topic) + " is not keyed by robot id";
  }
  return std::nullopt;
}

std::string format_statistics(std::string_view topic, const dds::SubscriberStatistics& stats,
                              std::optional<std::uint64_t> printed, std::uint64_t dropped) {
  std::ostringstream out;
  out << topic << ": " << stats.accepted << " accepted";
  if (printed) out << ", " << *printed << " printed";
  out << ", " << stats.rejected.total() << " rejected";
  if (stats.rejected.total() > 0) {
    out << " (";
    bool first = true;
    for (std::size_t i = 0; i < dds::kRejectReasonCount; ++i) {
      const auto reason = static_cast<dds::RejectReason>(i);
      if (stats.rejected[reason] == 0) continue;
      out << (first ? "" : ", ") << dds::to_string(reason) << ": " << stats.rejected[reason];
      first = false;
    }
    out << ")";
  }
  if (stats.samples_lost > 0) out << ", " << stats.samples_lost << " lost";
  if (dropped > 0) out << ", " << dropped << " dropped (output too slow)";
  return out.str();
}

}  // namespace react::inspect
