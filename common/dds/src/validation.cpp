#include "react/dds/validation.hpp"

#include <algorithm>
#include <charconv>

namespace react::dds {

std::string_view to_string(RejectReason reason) {
  switch (reason) {
    case RejectReason::kNonFinite:
      return "non-finite number";
    case RejectReason::kInconsistentSize:
      return "inconsistent size";
    case RejectReason::kUnknownRobot:
      return "unknown robot id";
    case RejectReason::kDuplicateId:
      return "duplicate id";
    case RejectReason::kNonPositiveDuration:
      return "non-positive duration";
    case RejectReason::kOutOfRange:
      return "out of range";
    case RejectReason::kInvalidEnum:
      return "invalid enum value";
    case RejectReason::kOutOfOrder:
      return "out-of-order sequence number";
    case RejectReason::kOtherRobotsIdentity:
      return "written by another robot's identity";
  }
  return "unknown reason";
}

std::optional<RobotId> robot_of_identity(std::string_view identity) {
  constexpr std::string_view kAgent = "agent";
  if (identity.size() <= kAgent.size() || identity.substr(0, kAgent.size()) != kAgent) {
    return std::nullopt;
  }
  RobotId id = 0;
  const char* first = identity.data() + kAgent.size();
  const char* last = identity.data() + identity.size();
  const auto [end, error] = std::from_chars(first, last, id);
  if (error != std::errc() || end != last || *first == '0') return std::nullopt;
  return id;
}

std::uint64_t RejectionCounts::total() const {
  std::uint64_t sum = 0;
  for (std::uint64_t count : by_reason) sum += count;
  return sum;
}

bool SequenceGate::accept(RobotId key, const WriterId& writer, std::uint64_t seq) {
  std::vector<Entry>& entries = writers_[key];
  ++clock_;
  for (Entry& entry : entries) {
    if (entry.writer != writer) continue;
    if (seq <= entry.seq) return false;
    entry.seq = seq;
    entry.used = clock_;
    return true;
  }
  if (entries.size() < kWritersPerKey) {
    entries.push_back(Entry{writer, seq, clock_});
    return true;
  }
  Entry& oldest = *std::min_element(entries.begin(), entries.end(),
                                    [](const Entry& a, const Entry& b) { return a.used < b.used; });
  oldest = Entry{writer, seq, clock_};
  return true;
}

std::optional<std::uint64_t> SequenceGate::last(RobotId key) const {
  auto it = writers_.find(key);
  if (it == writers_.end() || it->second.empty()) return std::nullopt;
  return std::max_element(it->second.begin(), it->second.end(),
                          [](const Entry& a, const Entry& b) { return a.used < b.used; })
      ->seq;
}

}  // namespace react::dds
