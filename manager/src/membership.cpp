#include "react/manager/membership.hpp"

#include <cmath>
#include <string>

namespace react::manager {

Result<bool> validate(const MembershipOptions& o) {
  if (!(std::isfinite(o.agent_timeout_s) && o.agent_timeout_s > 0.0 &&
        std::isfinite(o.fault_timeout_s) && o.fault_timeout_s > 0.0)) {
    return Error{"membership: agent_timeout_s and fault_timeout_s must be finite and > 0, got " +
                 std::to_string(o.agent_timeout_s) + " and " + std::to_string(o.fault_timeout_s)};
  }
  return true;
}

const std::set<RobotId>& Membership::update(
    TimeNs now, const std::map<RobotId, std::optional<AgentStatus>>& statuses) {
  if (!first_update_) first_update_ = now;
  const bool waited = now - *first_update_ > from_seconds(options_.agent_timeout_s);
  for (const auto& [id, status] : statuses) {
    if (!status) {
      if (waited) out_.insert(id);
      continue;
    }
    if (status->mode != AgentMode::kFault) {
      fault_since_.erase(id);
    } else if (!fault_since_.contains(id)) {
      fault_since_[id] = status->stamp;
    }
    const bool gone = now - status->stamp > from_seconds(options_.agent_timeout_s);
    const auto fault = fault_since_.find(id);
    const bool failed =
        fault != fault_since_.end() && now - fault->second > from_seconds(options_.fault_timeout_s);
    if (gone || failed) {
      out_.insert(id);
    } else if (status->mode != AgentMode::kFault) {
      out_.erase(id);
    }
  }
  return out_;
}

}  // namespace react::manager
