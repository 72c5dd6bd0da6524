#include "react/formation/column_selector.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <utility>

#include "errors.hpp"

namespace react::formation {
namespace {

constexpr double kWidthTolerance = 1e-9;   // [m], as in InterlacedGenerator::fit_columns
constexpr double kLengthTolerance = 1e-9;  // [m]: a profile that reaches the lookahead up to
                                           //   rounding covers it

using detail::format;
using detail::invalid;

// The narrowest sample of the window [.., s_end]: every sample with s <= s_end and the first one
// after it (the width at s_end lies between the two).
const WidthSample& narrowest(std::span<const WidthSample> profile, double s_end) {
  const WidthSample* result = &profile.front();
  for (const WidthSample& sample : profile) {
    if (sample.width < result->width) {
      result = &sample;
    }
    if (sample.s > s_end) {
      break;
    }
  }
  return *result;
}

std::optional<Error> check_profile(std::span<const WidthSample> profile) {
  if (profile.empty()) {
    return invalid("formation: the width profile is empty");
  }
  for (std::size_t i = 0; i < profile.size(); ++i) {
    const WidthSample& sample = profile[i];
    const std::string where = "width profile sample " + std::to_string(i);
    if (!std::isfinite(sample.s)) {
      return invalid("formation: " + where + ": s must be finite, got " + format(sample.s));
    }
    if (i > 0 && !(sample.s > profile[i - 1].s)) {
      return invalid("formation: " + where + ": s must increase strictly, got " + format(sample.s) +
                     " after " + format(profile[i - 1].s));
    }
    if (!std::isfinite(sample.width) || sample.width < 0.0) {
      return invalid("formation: " + where + ": width must be finite and >= 0, got " +
                     format(sample.width));
    }
  }
  return std::nullopt;
}

}  // namespace

std::string_view to_string(ColumnChange change) {
  switch (change) {
    case ColumnChange::kKeep:
      return "keep";
    case ColumnChange::kNarrow:
      return "narrow";
    case ColumnChange::kWiden:
      return "widen";
  }
  return "invalid";
}

std::optional<Error> validate(const ColumnSelectorOptions& options) {
  if (auto error = validate(options.layout)) {
    return error;
  }
  if (!std::isfinite(options.widening_band) || options.widening_band < 0.0) {
    return invalid("formation: widening_band must be finite and >= 0, got " +
                   format(options.widening_band));
  }
  if (options.lookahead_length &&
      (!std::isfinite(*options.lookahead_length) || *options.lookahead_length <= 0.0)) {
    return invalid("formation: lookahead_length must be finite and > 0, got " +
                   format(*options.lookahead_length));
  }
  if (!std::isfinite(options.lookahead_margin) || options.lookahead_margin < 0.0) {
    return invalid("formation: lookahead_margin must be finite and >= 0, got " +
                   format(options.lookahead_margin));
  }
  if (std::isnan(options.narrowing_horizon) || options.narrowing_horizon <= 0.0) {
    return invalid("formation: narrowing_horizon must be > 0, got " +
                   format(options.narrowing_horizon));
  }
  return std::nullopt;
}

Result<ColumnDecision> ColumnSelector::decide(int current_columns, int num_robots,
                                              std::span<const WidthSample> profile) const {
  if (auto error = validate(options_)) {
    return *error;
  }
  if (num_robots < 1) {
    return Error{ErrorCode::kNoRobots,
                 "formation: the number of robots must be >= 1, got " + std::to_string(num_robots)};
  }
  if (current_columns < 1) {
    return invalid("formation: the current number of columns must be >= 1, got " +
                   std::to_string(current_columns));
  }
  if (auto error = check_profile(profile)) {
    return *error;
  }
  const int cap = std::min(num_robots, options_.layout.max_columns);
  const int current = std::min(current_columns, cap);

  // Narrowing: at once, to what the narrowest width within the horizon holds.
  const WidthSample& limit = narrowest(profile, options_.narrowing_horizon);
  const Result<int> fit = generator_.fit_columns(num_robots, limit.width);
  if (!fit) {
    Error error = fit.error();
    error.message += " at s = " + format(limit.s) + " m";
    return error;
  }
  if (fit.value() < current) {
    return ColumnDecision{fit.value(), ColumnChange::kNarrow};
  }
  if (current < current_columns) {
    return ColumnDecision{current, ColumnChange::kNarrow};  // fewer robots or a lower cap
  }

  // Widening: the most columns whose band-widened width holds over their whole lookahead.
  const double current_length = generator_.length(num_robots, current).value();
  for (int columns = fit.value(); columns > current; --columns) {
    const double lookahead =
        options_.lookahead_length
            ? *options_.lookahead_length
            : std::max(current_length, generator_.length(num_robots, columns).value()) +
                  options_.lookahead_margin;
    if (profile.back().s + kLengthTolerance < lookahead) {
      continue;  // the profile does not show enough width ahead
    }
    const double needed = generator_.required_width(columns) + options_.widening_band;
    if (narrowest(profile, lookahead).width + kWidthTolerance >= needed) {
      return ColumnDecision{columns, ColumnChange::kWiden};
    }
  }
  return ColumnDecision{current, ColumnChange::kKeep};
}

std::vector<ShiftRange> lateral_shift_ranges(std::span<const WidthSample> profile, double required,
                                             std::optional<double> side_of) {
  if (profile.empty() || !std::isfinite(required) || required < 0.0) return {};
  // Each sample's runs, and which of them the formation gets to: the one holding the route point,
  // with side_of the one holding it beside the formation (s <= 0, where the formation is), and
  // those that overlap one got to at the sample before or after by `required` (one sweep ahead,
  // one back; a run behind a wall beside the route overlaps none).
  const std::size_t n = profile.size();
  std::vector<std::vector<LateralInterval>> runs(n);
  std::vector<std::vector<char>> reached(n);
  for (std::size_t k = 0; k < n; ++k) {
    const WidthSample& sample = profile[k];
    if (!std::isfinite(sample.width) || sample.width < 0.0 || !std::isfinite(sample.center)) {
      return {};
    }
    runs[k] = sample.free;
    if (runs[k].empty()) {
      runs[k].push_back({sample.center - 0.5 * sample.width, sample.center + 0.5 * sample.width});
    }
    for (std::size_t i = 0; i < runs[k].size(); ++i) {
      const LateralInterval& run = runs[k][i];
      // Finite, lo <= hi, ascending and disjoint (the merges below rely on it).
      if (!std::isfinite(run.lo) || !std::isfinite(run.hi) || run.lo > run.hi ||
          (i > 0 && run.lo <= runs[k][i - 1].hi)) {
        return {};
      }
      const bool holds_the_formation = side_of && sample.s <= 0.0 && run.contains(*side_of);
      reached[k].push_back(run.contains(0.0) || holds_the_formation ? 1 : 0);
    }
  }
  const auto spread = [&](std::size_t from, std::size_t to) {
    for (std::size_t i = 0; i < runs[to].size(); ++i) {
      for (std::size_t j = 0; !reached[to][i] && j < runs[from].size(); ++j) {
        const LateralInterval& a = runs[to][i];
        const LateralInterval& b = runs[from][j];
        if (reached[from][j] && std::min(a.hi, b.hi) - std::max(a.lo, b.lo) >= required) {
          reached[to][i] = 1;
        }
      }
    }
  };
  for (std::size_t k = 1; k < n; ++k) spread(k - 1, k);
  for (std::size_t k = n - 1; k > 0; --k) spread(k, k - 1);

  // The formation [shift - required / 2, shift + required / 2] inside a run got to, at every
  // sample: ranges and each sample's fits are ascending and disjoint, intersected in one merge.
  constexpr double kInf = std::numeric_limits<double>::infinity();
  std::vector<ShiftRange> ranges{{-kInf, kInf}};
  std::vector<ShiftRange> intersected;
  for (std::size_t k = 0; k < n && !ranges.empty(); ++k) {
    intersected.clear();
    std::size_t a = 0;
    for (std::size_t i = 0; i < runs[k].size() && a < ranges.size();) {
      if (!reached[k][i]) {
        ++i;
        continue;
      }
      const ShiftRange fit{runs[k][i].lo + 0.5 * required, runs[k][i].hi - 0.5 * required};
      const double lo = std::max(ranges[a].lo, fit.lo);
      const double hi = std::min(ranges[a].hi, fit.hi);
      if (lo <= hi) intersected.push_back({lo, hi});
      if (ranges[a].hi < fit.hi) {
        ++a;
      } else {
        ++i;
      }
    }
    ranges.swap(intersected);
  }
  if (!side_of || !std::isfinite(*side_of)) return ranges;
  // On side_of's side of every gap between two runs: no sample with a gap wholly between
  // side_of and the range (a run too narrow for the formation still has an obstacle beside it).
  const double x = *side_of;
  std::erase_if(ranges, [&](const ShiftRange& range) {
    const double y = range.nearest(x);
    for (const std::vector<LateralInterval>& sample_runs : runs) {
      for (std::size_t i = 1; i < sample_runs.size(); ++i) {
        if (std::min(x, y) <= sample_runs[i - 1].hi && sample_runs[i].lo <= std::max(x, y)) {
          return true;
        }
      }
    }
    return false;
  });
  return ranges;
}

}  // namespace react::formation
