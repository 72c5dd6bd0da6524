#pragma once

#include <limits>
#include <optional>
#include <span>
#include <string_view>
#include <utility>
#include <vector>

#include "react/formation/interlaced.hpp"
#include "react/formation/result.hpp"

// When to change the number of columns of the interlaced formation as the navigable width
// changes along the route (paper Sec. II-B: "significant changes in the navigable area
// invalidate the current formation"), with hysteresis so that the formation does not oscillate:
//
//  - Narrowing acts at once: if the narrowest width ahead (within narrowing_horizon) holds fewer
//    columns than the current count, the decision is that many columns, however far ahead the
//    narrowing is.
//  - Widening waits: C > current columns only when the width is at least
//    required_width(C) + widening_band over the whole lookahead window [.., L_C] ahead, L_C the
//    lookahead length (by default the longer of the current and the C-column formation plus
//    lookahead_margin), and only when the profile reaches L_C. The largest such C is chosen
//    (never more than the narrowing horizon holds, nor the robots, nor max_columns).
//
// The band makes a width that flickers (from one decision to the next) around a threshold hold
// the lower count; the window makes a width that alternates along the route do the same.
namespace react::formation {

// An interval across the route [lo, hi], positive left [m].
struct LateralInterval {
  double lo = 0.0;
  double hi = 0.0;  // >= lo
  bool contains(double x) const { return lo <= x && x <= hi; }
  // The point of the interval nearest x.
  double nearest(double x) const { return x < lo ? lo : (x > hi ? hi : x); }

  bool operator==(const LateralInterval&) const = default;
};

// The navigable width at arc length s along the reference path; s = 0 at the formation's front,
// increasing ahead. Samples at s < 0 (beside the formation) are allowed and count like the
// others. The width between samples is taken as unknown beyond the two samples around it: a
// window [.., s_end] includes every sample with s <= s_end and the first one after it.
struct WidthSample {
  WidthSample() = default;
  WidthSample(double s_m, double width_m, double center_m = 0.0,
              std::vector<LateralInterval> runs = {})
      : s(s_m), width(width_m), center(center_m), free(std::move(runs)) {}

  double s = 0.0;       // [m], finite, strictly increasing along the profile
  double width = 0.0;   // [m], finite, >= 0
  double center = 0.0;  // lateral offset of the free interval's centre, positive left [m]
  // Every free run across the route at s, ascending and disjoint, the one of width and center
  // among them (an obstacle on the route leaves one each side); empty: that one alone.
  std::vector<LateralInterval> free;

  bool operator==(const WidthSample&) const = default;
};

struct ColumnSelectorOptions {
  InterlacedOptions layout;  // required_width() and the formation lengths come from here

  // Widening needs this much width beyond required_width(C) [m], finite, >= 0; default 0.05.
  double widening_band = 0.05;
  // The length of width ahead that widening to C columns needs [m], finite, > 0; default none:
  // max(length of the current formation, length of the C-column one) + lookahead_margin.
  std::optional<double> lookahead_length;
  // Added to the formation length for the default lookahead [m], finite, >= 0; default 0.5.
  double lookahead_margin = 0.5;
  // How far ahead a narrowing counts [m], > 0 (may be infinite); default infinity: the whole
  // profile.
  double narrowing_horizon = std::numeric_limits<double>::infinity();
};

// Error::kInvalidArgument naming the first bad option (layout options included), or nothing.
std::optional<Error> validate(const ColumnSelectorOptions& options);

enum class ColumnChange { kKeep, kNarrow, kWiden };

// "keep", "narrow" or "widen".
std::string_view to_string(ColumnChange change);

struct ColumnDecision {
  int columns = 0;  // the column count to use from now on
  ColumnChange change = ColumnChange::kKeep;

  bool operator==(const ColumnDecision&) const = default;
};

// The lateral shifts of a formation `required` wide (InterlacedGenerator::required_width) at
// which it lies inside one of every sample's free runs (WidthSample::free) that it gets to: the
// columns spread across the navigable width (paper Sec. II-B) where an obstacle on or beside the
// route leaves more of it on one side. A run is got to if it holds the route point (or, with
// side_of, side_of at a sample beside the formation, s <= 0) or overlaps one got to at the
// neighbouring sample by `required`: a corridor behind a wall beside the route never is.
// Disjoint ranges, ascending; between two of them some sample blocks the formation, so moving
// from one to the other drives it through an obstacle. None where no one shift fits every
// sample (or the profile is empty, or a sample, a run or `required` not finite, a run's lo above
// its hi, runs not ascending and disjoint, `required` negative). With side_of (a shift): only
// the ranges on its side of every gap between two runs, at every sample, so that moving there
// from side_of does not take the formation's centre across an obstacle. Shown by
// LateralShiftRanges.*.
using ShiftRange = LateralInterval;
std::vector<ShiftRange> lateral_shift_ranges(std::span<const WidthSample> profile, double required,
                                             std::optional<double> side_of = std::nullopt);

class ColumnSelector {
 public:
  explicit ColumnSelector(const ColumnSelectorOptions& options = {})
      : options_(options), generator_(options.layout) {}

  const ColumnSelectorOptions& options() const { return options_; }

  // The column count for num_robots robots, now in current_columns columns, given the width
  // profile ahead. A current count above what the robots or max_columns allow is reduced
  // (kNarrow). Errors: kNoRobots; kInvalidArgument (bad option, current_columns < 1, empty
  // profile, non-finite or decreasing s, non-finite or negative width); kTooNarrow (within the
  // narrowing horizon the width does not hold one column; the message says where).
  Result<ColumnDecision> decide(int current_columns, int num_robots,
                                std::span<const WidthSample> profile) const;

 private:
  ColumnSelectorOptions options_;
  InterlacedGenerator generator_;
};

}  // namespace react::formation
