#pragma once

#include <map>
#include <optional>
#include <set>

#include "react/core/agent_status.hpp"
#include "react/core/ids.hpp"
#include "react/core/result.hpp"
#include "react/core/time.hpp"

// Which robots the formation counts on (issue: a failed robot): a robot is left out while its
// agent is gone (no react/agent_status for agent_timeout_s: killed, cut off, its host down) or
// has been in mode fault for fault_timeout_s; it is taken back once its agent reports again
// and is not in fault (a restarted agent reports mode idle: it has no slot yet). Pure: the
// caller passes time and the latest statuses (membership_test in tests/manager).
namespace react::manager {

struct MembershipOptions {
  // [s], > 0; default 1.5: the agents report at least every 0.2 s (status_rate_hz 5).
  double agent_timeout_s = 1.5;
  // [s], > 0; default 7.0: longer than the agent's own recovery, up to max_fault_resets (3)
  // resets fault_reset_interval_s (2 s) apart, of which the first may come too early (a drive
  // still in its fault reaction after the simulator paused recovered on the second, 4.1 s after
  // the fault: SystemFaults.APausedSimBridge...).
  double fault_timeout_s = 7.0;
};

// An error naming the bad option, else true.
Result<bool> validate(const MembershipOptions& options);

class Membership {
 public:
  explicit Membership(const MembershipOptions& options = {}) : options_(options) {}

  // The robots left out at `now`, given each robot's latest status (none: never heard). A
  // robot never heard from is left out once agent_timeout_s has passed since the first
  // update (a manager restarted while that agent was gone; at a fresh start the manager waits
  // for every agent before the first update).
  const std::set<RobotId>& update(TimeNs now,
                                  const std::map<RobotId, std::optional<AgentStatus>>& statuses);

  const std::set<RobotId>& out() const { return out_; }
  // Leaves `id` out until its agent reports, not in fault (a resumed formation without it).
  void leave_out(RobotId id) { out_.insert(id); }

 private:
  MembershipOptions options_;
  std::optional<TimeNs> first_update_;
  std::map<RobotId, TimeNs> fault_since_;
  std::set<RobotId> out_;
};

}  // namespace react::manager
