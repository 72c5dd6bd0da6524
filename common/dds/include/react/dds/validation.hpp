#pragma once

#include <array>
#include <cstdint>
#include <initializer_list>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "react/core/ids.hpp"

// Validation of incoming samples (DESIGN.md "Layering"): every sample that reaches the
// algorithms has passed these rules; what fails is rejected, counted per reason and logged at a
// limited rate. The rules themselves live with the conversions (conversion.hpp).
namespace react::dds {

// Why a sample was rejected. Counted separately per subscriber.
enum class RejectReason : std::uint8_t {
  kNonFinite,            // a NaN or infinite number where a finite one is required
  kInconsistentSize,     // sizes that do not fit together or exceed a bound
  kUnknownRobot,         // a robot id that is not in the fleet
  kDuplicateId,          // the same robot or obstacle id twice in one sample
  kNonPositiveDuration,  // a duration or time step <= 0
  kOutOfRange,           // a number outside its documented range
  kInvalidEnum,          // an enum value or flag bit the receiver does not know
  kOutOfOrder,           // a sequence number not above the last one from the same writer
  kOtherRobotsIdentity,  // with DDS Security: a robot's sample written by another robot's agent
};
inline constexpr std::size_t kRejectReasonCount = 9;

std::string_view to_string(RejectReason reason);

// The robot whose agent a DDS Security identity is ("agent3": 3, deploy/security), if it is
// one; a reader with security on accepts a robot's samples from an agent's identity only when
// they are that agent's robot's (kOtherRobotsIdentity).
std::optional<RobotId> robot_of_identity(std::string_view identity);

// A rejected sample: the reason (for counting) and what exactly was wrong (for the log).
struct Rejection {
  RejectReason reason;
  std::string detail;
};

// Rejections counted per reason.
struct RejectionCounts {
  std::array<std::uint64_t, kRejectReasonCount> by_reason{};

  std::uint64_t operator[](RejectReason reason) const {
    return by_reason[static_cast<std::size_t>(reason)];
  }
  std::uint64_t total() const;
};

// The robot ids a process accepts (the fleet's). `any()` accepts every id: for tools that
// inspect traffic without knowing the fleet.
class RobotRoster {
 public:
  static RobotRoster any() { return RobotRoster(); }
  explicit RobotRoster(std::set<RobotId> ids) : ids_(std::move(ids)), accept_any_(false) {}
  RobotRoster(std::initializer_list<RobotId> ids) : RobotRoster(std::set<RobotId>(ids)) {}
  explicit RobotRoster(const std::vector<RobotId>& ids)
      : RobotRoster(std::set<RobotId>(ids.begin(), ids.end())) {}

  bool contains(RobotId id) const { return accept_any_ || ids_.count(id) > 0; }
  bool accepts_any() const { return accept_any_; }
  const std::set<RobotId>& ids() const { return ids_; }

 private:
  RobotRoster() = default;
  std::set<RobotId> ids_;
  bool accept_any_ = true;
};

// Identifies the writer of a sample (its DDS GUID).
using WriterId = std::array<std::uint8_t, 16>;

// Accepts a sample only if its sequence number is above the last one accepted for the same key
// from the same writer. Each writer has its own sequence, so a restarted process (a new writer)
// starts afresh and never locks its robot out, even while the old writer is still matched. The
// last kWritersPerKey writers are remembered per key; an older one counts as new again.
class SequenceGate {
 public:
  static constexpr std::size_t kWritersPerKey = 4;

  bool accept(RobotId key, const WriterId& writer, std::uint64_t seq);
  // The sequence number accepted last for `key` (from whichever writer), if any.
  std::optional<std::uint64_t> last(RobotId key) const;

 private:
  struct Entry {
    WriterId writer;
    std::uint64_t seq;
    std::uint64_t used;  // when this writer last had a sample accepted (gate-local clock)
  };
  std::map<RobotId, std::vector<Entry>> writers_;
  std::uint64_t clock_ = 0;
};

}  // namespace react::dds
