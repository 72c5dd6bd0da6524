#include "react/dds/validation.hpp"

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
  auto it = last_.find(key);
  if (it == last_.end()) {
    last_.emplace(key, Last{writer, seq});
    return true;
  }
  if (it->second.writer != writer || seq > it->second.seq) {
    it->second = Last{writer, seq};
    return true;
  }
  return false;
}

std::optional<std::uint64_t> SequenceGate::last(RobotId key) const {
  auto it = last_.find(key);
  if (it == last_.end()) return std::nullopt;
  return it->second.seq;
}

}  // namespace react::dds
