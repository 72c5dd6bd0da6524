#include "react/dds/validation.hpp"

#include <algorithm>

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
  }
  return "unknown reason";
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
