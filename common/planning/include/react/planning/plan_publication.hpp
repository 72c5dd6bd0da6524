#pragma once

#include <optional>

#include "react/core/result.hpp"
#include "react/core/time.hpp"
#include "react/core/trajectory.hpp"

// Which of a robot's new plans go on react/trajectory (send on delta). Every agent reads every
// other's plans, so N robots at 20 Hz make 20 N (N - 1) deliveries a second; consecutive plans
// of a robot driving in formation differ by millimetres, and the others evaluate a trajectory at
// global time (paper Sec. IV-C), so the last one sent stands for the next few. A new plan is
// sent when it leaves the last one sent by more than `tolerance_m` anywhere within `window_s`
// ahead, when the last one sent is `max_interval_s` old, or on a new formation; otherwise the
// others keep the last one, which the robot's own plan stays within tolerance_m of over the
// window (well inside the 0.08 m by which the planner's collision penalties start before their
// thresholds).
namespace react::planning {

struct PlanPublicationOptions {
  // [m], >= 0: a plan this close to the last one sent over the window is not sent; 0 sends every
  // new plan. Default 0.02.
  double tolerance_m = 0.02;
  // [s], > 0: how far ahead the two are compared, from the new plan's start. Default 1.5 (the
  // safety check's horizon).
  double window_s = 1.5;
  // [s], > 0: a plan is sent at least this often. Default 0.15: within react/trajectory's 200 ms
  // deadline, so a reader never sees a missed deadline from an agent that plans.
  double max_interval_s = 0.15;
};

// An error naming the first bad option, else true.
Result<bool> validate(const PlanPublicationOptions& options);

class PlanPublication {
 public:
  // Errors: validate(options).
  static Result<PlanPublication> create(const PlanPublicationOptions& options = {});

  const PlanPublicationOptions& options() const { return options_; }

  // Whether the new plan `plan`, made at `now`, is to be sent; if so it becomes the last one
  // sent. A plan whose seq is not above the last one sent (a kept plan) is never sent again.
  bool offer(const PlannedTrajectory& plan, TimeNs now);

  // The last plan sent, if any.
  const std::optional<PlannedTrajectory>& last_sent() const { return last_; }
  // Deviation of `plan` from the last one sent over the window from `now` [m] (+inf without one).
  double deviation(const PlannedTrajectory& plan, TimeNs now) const;

 private:
  explicit PlanPublication(const PlanPublicationOptions& options) : options_(options) {}

  PlanPublicationOptions options_;
  std::optional<PlannedTrajectory> last_;
  TimeNs last_sent_at_ = 0;
};

}  // namespace react::planning
