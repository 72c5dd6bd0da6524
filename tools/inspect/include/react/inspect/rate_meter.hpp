#pragma once

#include <cstddef>
#include <map>
#include <optional>
#include <string>

#include "react/core/ids.hpp"
#include "react/core/time.hpp"

// What `react_inspect hz` measures: arrival rates and periods per window, per key (robot id)
// and over all keys. Pure: the caller supplies arrival times (react_inspect: a steady clock at
// reception, since sample stamps may come from another host's clock).
namespace react::inspect {

struct RateStats {
  std::size_t samples = 0;  // arrivals in the window
  double rate_hz = 0.0;     // samples / window length
  // Periods between consecutive arrivals that ended in the window (the first one may have
  // started in the previous window) [s]; unset without any.
  std::optional<double> min_period_s;
  std::optional<double> max_period_s;
  std::optional<double> mean_period_s;
};

struct RateReport {
  double window_s = 0.0;
  RateStats overall;
  // Every key seen since the meter started, including those silent in this window: a robot
  // that stopped publishing shows 0 samples rather than vanishing.
  std::map<RobotId, RateStats> per_key;
};

class RateMeter {
 public:
  explicit RateMeter(TimeNs start) : window_start_(start) {}

  void record(RobotId key, TimeNs arrival);
  // Closes the window [start, now), returns its report and starts the next one at `now`.
  RateReport take(TimeNs now);

 private:
  struct Track {
    std::optional<TimeNs> last_arrival;  // kept across windows
    std::size_t samples = 0;
    std::size_t periods = 0;
    TimeNs min_period = 0;
    TimeNs max_period = 0;
    TimeNs period_sum = 0;

    void record(TimeNs arrival);
    RateStats take(double window_s);
  };

  TimeNs window_start_;
  Track overall_;
  std::map<RobotId, Track> keys_;
};

// The report as text lines: "window 1.000 s: 40 samples 39.98 Hz period ..." then, when
// `keyed`, one indented line per robot.
std::string format_report(const RateReport& report, bool keyed);

}  // namespace react::inspect
