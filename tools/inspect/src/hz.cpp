#include <algorithm>
#include <mutex>
#include <ostream>

#include "react/dds/subscriber.hpp"
#include "react/inspect/commands.hpp"
#include "react/inspect/rate_meter.hpp"
#include "react/inspect/topics.hpp"

namespace react::inspect {
namespace {

using Clock = std::chrono::steady_clock;

TimeNs to_ns(Clock::time_point t) {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(t.time_since_epoch()).count();
}

// Waits until `until` unless a stop is requested first; true if it was. StopRequested may
// return early (a signal other than the ones it waits for), hence the loop.
bool stop_requested_before(const StopRequested& stop, Clock::time_point until) {
  while (true) {
    const auto left = std::chrono::ceil<std::chrono::milliseconds>(until - Clock::now());
    if (left.count() <= 0) return stop(std::chrono::milliseconds(0));
    if (stop(left)) return true;
  }
}

template <class Topic>
int hz(dds::Participant& participant, const HzOptions& options, const StopRequested& stop,
       std::ostream& out, std::ostream& err) {
  std::mutex mutex;
  const Clock::time_point start = Clock::now();
  RateMeter meter(to_ns(start));  // guarded by mutex
  typename dds::Subscriber<Topic>::Options subscriber_options;
  subscriber_options.roster = options.roster;
  subscriber_options.on_sample = [&](const typename Topic::Sample& sample) {
    std::lock_guard lock(mutex);
    // Read under the lock, so that arrival times reach the meter in order.
    meter.record(Topic::key(sample), to_ns(Clock::now()));
  };
  dds::Subscriber<Topic> subscriber(participant, subscriber_options);

  const Clock::time_point deadline =
      options.duration ? start + *options.duration : Clock::time_point::max();
  std::uint64_t rejected_before = 0;
  Clock::time_point window_end = std::min(start + options.window, deadline);
  while (!stop_requested_before(stop, window_end)) {
    RateReport report;
    {
      std::lock_guard lock(mutex);
      report = meter.take(to_ns(Clock::now()));
    }
    out << format_report(report, Topic::kKeyed) << '\n';
    const std::uint64_t rejected = subscriber.statistics().rejected.total();
    if (rejected > rejected_before) {
      out << "  rejected " << rejected - rejected_before << " invalid samples (see the log)\n";
    }
    rejected_before = rejected;
    out.flush();
    if (window_end >= deadline) break;
    // From now rather than from the previous end: a late wake-up on a loaded machine shifts the
    // windows instead of producing a burst of short ones.
    window_end = std::min(Clock::now() + options.window, deadline);
  }
  err << "react_inspect: "
      << format_statistics(Topic::kName, subscriber.statistics(), std::nullopt, 0) << '\n';
  return kExitOk;
}

}  // namespace

int run_hz(dds::Participant& participant, const HzOptions& options, const StopRequested& stop,
           std::ostream& out, std::ostream& err) {
  int code = kExitUsage;
  visit_topic(options.topic,
              [&]<class Topic>() { code = hz<Topic>(participant, options, stop, out, err); });
  return code;
}

}  // namespace react::inspect
