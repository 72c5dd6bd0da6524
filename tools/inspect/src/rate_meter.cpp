#include "react/inspect/rate_meter.hpp"

#include <algorithm>
#include <iomanip>
#include <sstream>

namespace react::inspect {

void RateMeter::Track::record(TimeNs arrival) {
  ++samples;
  if (last_arrival) {
    // Arrival times should be monotonic; an out-of-order one must still not make a period
    // negative and distort min and mean.
    const TimeNs period = std::max<TimeNs>(0, arrival - *last_arrival);
    min_period = periods == 0 ? period : std::min(min_period, period);
    max_period = periods == 0 ? period : std::max(max_period, period);
    period_sum += period;
    ++periods;
  }
  last_arrival = std::max(arrival, last_arrival.value_or(arrival));
}

RateStats RateMeter::Track::take(double window_s) {
  RateStats stats;
  stats.samples = samples;
  stats.rate_hz = window_s > 0.0 ? static_cast<double>(samples) / window_s : 0.0;
  if (periods > 0) {
    stats.min_period_s = to_seconds(min_period);
    stats.max_period_s = to_seconds(max_period);
    stats.mean_period_s = to_seconds(period_sum) / static_cast<double>(periods);
  }
  const std::optional<TimeNs> last = last_arrival;
  *this = Track{};
  last_arrival = last;
  return stats;
}

void RateMeter::record(RobotId key, TimeNs arrival) {
  overall_.record(arrival);
  keys_[key].record(arrival);
}

RateReport RateMeter::take(TimeNs now) {
  RateReport report;
  report.window_s = to_seconds(now - window_start_);
  report.overall = overall_.take(report.window_s);
  for (auto& [key, track] : keys_) report.per_key[key] = track.take(report.window_s);
  window_start_ = now;
  return report;
}

namespace {

void write_stats(std::ostream& out, const RateStats& stats) {
  out << stats.samples << (stats.samples == 1 ? " sample " : " samples ") << std::setprecision(2)
      << stats.rate_hz << " Hz";
  if (stats.mean_period_s) {
    out << std::setprecision(1) << " period min " << *stats.min_period_s * 1e3 << " ms max "
        << *stats.max_period_s * 1e3 << " ms mean " << *stats.mean_period_s * 1e3 << " ms";
  } else {
    out << " period -";
  }
}

}  // namespace

std::string format_report(const RateReport& report, bool keyed) {
  std::ostringstream out;
  out << std::fixed << "window " << std::setprecision(3) << report.window_s << " s: ";
  write_stats(out, report.overall);
  if (keyed) {
    for (const auto& [key, stats] : report.per_key) {
      out << "\n  robot " << key << ": ";
      write_stats(out, stats);
    }
  }
  return out.str();
}

}  // namespace react::inspect
