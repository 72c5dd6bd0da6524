#include "react/planning/plan_publication.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace react::planning {
namespace {

// The two plans are compared at this step over the window [s].
constexpr double kCompareStep = 0.05;

}  // namespace

Result<bool> validate(const PlanPublicationOptions& options) {
  if (!(std::isfinite(options.tolerance_m) && options.tolerance_m >= 0.0)) {
    return Error{"plan publication: tolerance_m must be finite and >= 0, got " +
                 std::to_string(options.tolerance_m)};
  }
  if (!(std::isfinite(options.window_s) && options.window_s > 0.0)) {
    return Error{"plan publication: window_s must be finite and > 0, got " +
                 std::to_string(options.window_s)};
  }
  if (!(std::isfinite(options.max_interval_s) && options.max_interval_s > 0.0)) {
    return Error{"plan publication: max_interval_s must be finite and > 0, got " +
                 std::to_string(options.max_interval_s)};
  }
  return true;
}

Result<PlanPublication> PlanPublication::create(const PlanPublicationOptions& options) {
  if (Result<bool> valid = validate(options); !valid.ok()) return valid.error();
  return PlanPublication(options);
}

double PlanPublication::deviation(const PlannedTrajectory& plan, TimeNs now) const {
  if (!last_) return std::numeric_limits<double>::infinity();
  const TimeNs from = std::max(now, plan.start_time);
  const auto steps = static_cast<int>(std::ceil(options_.window_s / kCompareStep));
  double worst = 0.0;
  for (int k = 0; k <= steps; ++k) {
    const TimeNs t = from + from_seconds(std::min(k * kCompareStep, options_.window_s));
    worst = std::max(worst, (plan.position_at(t) - last_->position_at(t)).norm());
  }
  return worst;
}

bool PlanPublication::offer(const PlannedTrajectory& plan, TimeNs now) {
  if (last_ && plan.seq <= last_->seq) return false;
  const bool send = !last_ || options_.tolerance_m == 0.0 ||
                    plan.formation_id != last_->formation_id ||
                    now - last_sent_at_ >= from_seconds(options_.max_interval_s) ||
                    !(deviation(plan, now) <= options_.tolerance_m);
  if (!send) return false;
  if (last_) {
    *last_ = plan;  // reuses the pieces' storage
  } else {
    last_ = plan;
  }
  last_sent_at_ = now;
  return true;
}

}  // namespace react::planning
