#include "react/formation/column_selector.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <optional>
#include <utility>
#include <vector>

namespace react::formation {
namespace {

// 7 robots of the paper; required_width = 0.39, 0.89, 1.39 m for 1, 2, 3 columns. Lengths:
// 3 columns 1.2 m, 2 columns 1.8 m, 1 column 3.6 m.
ColumnSelectorOptions paper_options() {
  ColumnSelectorOptions options;
  options.layout.lateral_spacing = 0.5;
  options.layout.longitudinal_spacing = 0.3;
  options.layout.robot_width = 0.19;
  options.layout.safety_margin = 0.1;
  return options;
}

constexpr int kRobots = 7;

// Samples every 0.1 m on [from, to] of width(s).
std::vector<WidthSample> profile(double from, double to,
                                 const std::function<double(double)>& width) {
  std::vector<WidthSample> samples;
  const int n = static_cast<int>(std::lround((to - from) / 0.1));
  for (int i = 0; i <= n; ++i) {
    const double s = from + 0.1 * i;
    samples.push_back({s, width(s)});
  }
  return samples;
}

std::vector<WidthSample> uniform(double width, double length = 5.0) {
  return profile(0.0, length, [width](double) { return width; });
}

ColumnDecision decide(const ColumnSelector& selector, int current,
                      const std::vector<WidthSample>& samples, int robots = kRobots) {
  const Result<ColumnDecision> result = selector.decide(current, robots, samples);
  EXPECT_TRUE(result.ok()) << (result.ok() ? "" : result.error().message);
  return result.ok() ? *result : ColumnDecision{-1, ColumnChange::kKeep};
}

TEST(ColumnSelector, KeepsAFittingFormation) {
  const ColumnSelector selector(paper_options());
  EXPECT_EQ(decide(selector, 3, uniform(1.5)), (ColumnDecision{3, ColumnChange::kKeep}));
  EXPECT_EQ(decide(selector, 2, uniform(1.2)), (ColumnDecision{2, ColumnChange::kKeep}));
  EXPECT_EQ(decide(selector, 1, uniform(0.5)), (ColumnDecision{1, ColumnChange::kKeep}));
}

TEST(ColumnSelector, NarrowingActsAtOnce) {
  const ColumnSelector selector(paper_options());
  // A passage of 1.0 m (two columns) 3 m ahead, for 2 m.
  const auto passage = profile(0.0, 8.0, [](double s) { return s >= 3.0 && s < 5.0 ? 1.0 : 2.0; });
  EXPECT_EQ(decide(selector, 3, passage), (ColumnDecision{2, ColumnChange::kNarrow}));
  // Straight from 3 to 1 column.
  const auto narrow = profile(0.0, 8.0, [](double s) { return s >= 3.0 ? 0.6 : 2.0; });
  EXPECT_EQ(decide(selector, 3, narrow), (ColumnDecision{1, ColumnChange::kNarrow}));
  // No band on narrowing: 1.39 m still holds 3 columns, 1.389 m does not.
  EXPECT_EQ(decide(selector, 3, uniform(1.39)).columns, 3);
  EXPECT_EQ(decide(selector, 3, uniform(1.389)).columns, 2);
}

TEST(ColumnSelector, NarrowingHorizonLimitsHowFarAheadANarrowingCounts) {
  ColumnSelectorOptions options = paper_options();
  options.narrowing_horizon = 3.0;
  const ColumnSelector selector(options);
  const auto far = profile(0.0, 8.0, [](double s) { return s >= 4.0 ? 1.0 : 1.6; });
  EXPECT_EQ(decide(selector, 3, far), (ColumnDecision{3, ColumnChange::kKeep}));
  // The first sample beyond the horizon counts (the width at the horizon lies before it).
  const auto edge = profile(0.0, 8.0, [](double s) { return s > 3.05 ? 1.0 : 1.6; });
  EXPECT_EQ(decide(selector, 3, edge), (ColumnDecision{2, ColumnChange::kNarrow}));
  // Without the horizon, the whole profile counts.
  EXPECT_EQ(decide(ColumnSelector(paper_options()), 3, far).columns, 2);
}

TEST(ColumnSelector, WideningWaitsForEnoughLengthAhead) {
  const ColumnSelector selector(paper_options());
  // Default lookahead from 2 columns: max(1.8, 1.2) + 0.5 = 2.3 m of >= 1.39 + 0.05 m.
  const auto wide_from = [](double start) {
    return profile(0.0, 6.0, [start](double s) { return s >= start ? 1.6 : 1.0; });
  };
  EXPECT_EQ(decide(selector, 2, wide_from(0.0)), (ColumnDecision{3, ColumnChange::kWiden}));
  EXPECT_EQ(decide(selector, 2, wide_from(1.0)).columns, 2);  // a narrow part inside the window
  EXPECT_EQ(decide(selector, 2, wide_from(2.0)).columns, 2);
  // A wide stretch shorter than the lookahead, then narrow again: no widening.
  const auto short_wide = profile(0.0, 6.0, [](double s) { return s < 2.0 ? 1.6 : 1.0; });
  EXPECT_EQ(decide(selector, 2, short_wide).columns, 2);
  // A profile that ends before the lookahead does not show enough: no widening.
  EXPECT_EQ(decide(selector, 2, uniform(1.6, 2.2)).columns, 2);
  EXPECT_EQ(decide(selector, 2, uniform(1.6, 2.3)).columns, 3);
  // Widening may add several columns at once, as many as the window holds.
  EXPECT_EQ(decide(selector, 1, uniform(1.6, 6.0)), (ColumnDecision{3, ColumnChange::kWiden}));
  EXPECT_EQ(decide(selector, 1, uniform(1.0, 6.0)), (ColumnDecision{2, ColumnChange::kWiden}));
  // From one column (3.6 m long) the default lookahead is 4.1 m.
  EXPECT_EQ(decide(selector, 1, uniform(1.6, 4.0)).columns, 1);
  EXPECT_EQ(decide(selector, 1, uniform(1.6, 4.1)).columns, 3);
}

TEST(ColumnSelector, FixedLookaheadLength) {
  ColumnSelectorOptions options = paper_options();
  options.lookahead_length = 1.0;
  const ColumnSelector selector(options);
  EXPECT_EQ(decide(selector, 2, uniform(1.6, 1.0)).columns, 3);
  EXPECT_EQ(decide(selector, 2, uniform(1.6, 0.9)).columns, 2);
  // Beyond the lookahead a narrowing still counts (it is within the narrowing horizon).
  const auto later = profile(0.0, 6.0, [](double s) { return s < 3.0 ? 1.6 : 1.0; });
  EXPECT_EQ(decide(selector, 2, later).columns, 2);
}

TEST(ColumnSelector, WideningNeedsTheBand) {
  const ColumnSelector selector(paper_options());
  EXPECT_EQ(decide(selector, 2, uniform(1.43)).columns, 2);
  EXPECT_EQ(decide(selector, 2, uniform(1.44)).columns, 3);
  ColumnSelectorOptions no_band = paper_options();
  no_band.widening_band = 0.0;
  EXPECT_EQ(decide(ColumnSelector(no_band), 2, uniform(1.39)).columns, 3);
}

TEST(ColumnSelector, AWidthFlickeringAroundAThresholdDoesNotOscillate) {
  const ColumnSelector selector(paper_options());
  // From one decision to the next the measured width alternates around 1.39 m.
  int columns = 3;
  int changes = 0;
  for (int i = 0; i < 40; ++i) {
    const double width = i % 2 == 0 ? 1.395 : 1.385;
    const ColumnDecision decision = decide(selector, columns, uniform(width));
    changes += decision.columns != columns ? 1 : 0;
    columns = decision.columns;
  }
  EXPECT_EQ(columns, 2);
  EXPECT_EQ(changes, 1);  // one narrowing, never back

  // Along the route, the width alternates every 0.5 m between 1.38 and 1.6 m.
  const auto ripple = profile(0.0, 6.0, [](double s) {
    return static_cast<int>(std::floor(s / 0.5)) % 2 == 0 ? 1.6 : 1.38;
  });
  EXPECT_EQ(decide(selector, 3, ripple).columns, 2);
  EXPECT_EQ(decide(selector, 2, ripple).columns, 2);
}

TEST(ColumnSelector, DrivingThroughANarrowing) {
  // The formation's front moves from s = 0 to 20 m of a route 1.6 m wide except 0.9 m on
  // [6, 10) m (the paper's 3 -> 2 -> 3 transition); the profile is the 5 m ahead of the front.
  const ColumnSelector selector(paper_options());
  const auto route_width = [](double s) { return s >= 6.0 && s < 10.0 ? 0.9 : 1.6; };
  int columns = 3;
  std::vector<std::pair<double, int>> changes;
  for (int step = 0; step <= 200; ++step) {
    const double front = 0.1 * step;
    const auto ahead = profile(0.0, 5.0, [&](double s) { return route_width(front + s); });
    const ColumnDecision decision = decide(selector, columns, ahead);
    if (decision.columns != columns) {
      changes.emplace_back(front, decision.columns);
    }
    columns = decision.columns;
  }
  ASSERT_EQ(changes.size(), 2u);
  // Narrowing as soon as the narrow part enters the 5 m profile.
  EXPECT_NEAR(changes[0].first, 1.0, 1e-9);
  EXPECT_EQ(changes[0].second, 2);
  // Widening once the front is at 10 m: the next 2.3 m ahead are all wide.
  EXPECT_NEAR(changes[1].first, 10.0, 1e-9);
  EXPECT_EQ(changes[1].second, 3);
}

TEST(ColumnSelector, ReducesACountAboveTheRobotsOrTheCap) {
  const ColumnSelector selector(paper_options());
  EXPECT_EQ(decide(selector, 5, uniform(5.0), 3), (ColumnDecision{3, ColumnChange::kNarrow}));
  ColumnSelectorOptions capped = paper_options();
  capped.layout.max_columns = 2;
  EXPECT_EQ(decide(ColumnSelector(capped), 3, uniform(5.0)),
            (ColumnDecision{2, ColumnChange::kNarrow}));
  EXPECT_EQ(decide(ColumnSelector(capped), 1, uniform(5.0)),
            (ColumnDecision{2, ColumnChange::kWiden}));
}

TEST(ColumnSelector, SamplesBehindTheFrontCount) {
  const ColumnSelector selector(paper_options());
  auto samples = profile(-1.0, 5.0, [](double s) { return s < -0.5 ? 1.0 : 1.6; });
  EXPECT_EQ(decide(selector, 3, samples).columns, 2);
  EXPECT_EQ(decide(selector, 2, samples).columns, 2);
}

TEST(ColumnSelector, TooNarrowIsAClearError) {
  const ColumnSelector selector(paper_options());
  const auto blocked = profile(0.0, 5.0, [](double s) { return s >= 2.5 ? 0.3 : 2.0; });
  const Result<ColumnDecision> result = selector.decide(3, kRobots, blocked);
  ASSERT_FALSE(result.ok());
  EXPECT_EQ(result.error().code, ErrorCode::kTooNarrow);
  EXPECT_NE(result.error().message.find("s = 2.5"), std::string::npos) << result.error().message;
}

TEST(ColumnSelector, BadInputIsAClearError) {
  const ColumnSelector selector(paper_options());
  const auto code = [&](int current, int robots, std::vector<WidthSample> samples) {
    const Result<ColumnDecision> result = selector.decide(current, robots, samples);
    EXPECT_FALSE(result.ok());
    return result.ok() ? ErrorCode::kInvalidArgument : result.error().code;
  };
  EXPECT_EQ(code(3, 0, uniform(2.0)), ErrorCode::kNoRobots);
  EXPECT_EQ(code(0, kRobots, uniform(2.0)), ErrorCode::kInvalidArgument);
  EXPECT_EQ(code(-1, kRobots, uniform(2.0)), ErrorCode::kInvalidArgument);
  EXPECT_EQ(code(3, kRobots, {}), ErrorCode::kInvalidArgument);
  EXPECT_EQ(code(3, kRobots, {{0.0, 2.0}, {0.0, 2.0}}), ErrorCode::kInvalidArgument);
  EXPECT_EQ(code(3, kRobots, {{1.0, 2.0}, {0.5, 2.0}}), ErrorCode::kInvalidArgument);
  const double nan = std::nan("");
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(code(3, kRobots, {{0.0, 2.0}, {nan, 2.0}}), ErrorCode::kInvalidArgument);
  EXPECT_EQ(code(3, kRobots, {{0.0, 2.0}, {inf, 2.0}}), ErrorCode::kInvalidArgument);
  EXPECT_EQ(code(3, kRobots, {{0.0, 2.0}, {1.0, nan}}), ErrorCode::kInvalidArgument);
  EXPECT_EQ(code(3, kRobots, {{0.0, 2.0}, {1.0, inf}}), ErrorCode::kInvalidArgument);
  EXPECT_EQ(code(3, kRobots, {{0.0, 2.0}, {1.0, -0.1}}), ErrorCode::kInvalidArgument);

  const auto rejects = [](ColumnSelectorOptions options, const char* name) {
    const std::optional<Error> error = validate(options);
    ASSERT_TRUE(error.has_value()) << name;
    EXPECT_NE(error->message.find(name), std::string::npos) << error->message;
    EXPECT_EQ(ColumnSelector(options).decide(3, kRobots, uniform(2.0)).error(), *error);
  };
  ColumnSelectorOptions options = paper_options();
  options.widening_band = -0.1;
  rejects(options, "widening_band");
  options = paper_options();
  options.lookahead_length = 0.0;
  rejects(options, "lookahead_length");
  options.lookahead_length = std::numeric_limits<double>::infinity();
  rejects(options, "lookahead_length");
  options = paper_options();
  options.lookahead_margin = std::nan("");
  rejects(options, "lookahead_margin");
  options = paper_options();
  options.narrowing_horizon = 0.0;
  rejects(options, "narrowing_horizon");
  options = paper_options();
  options.layout.longitudinal_spacing = 0.0;
  rejects(options, "longitudinal_spacing");
  EXPECT_FALSE(validate(ColumnSelectorOptions{}).has_value());
  EXPECT_EQ(to_string(ColumnChange::kWiden), "widen");
}

// The shifts at which a formation 1 m wide stays inside every sample's free interval: around
// the route where the intervals are, off it where one lies to a side, none where they do not
// overlap by 1 m.
TEST(LateralShiftRanges, FitTheFormationInsideEveryFreeInterval) {
  const std::vector<WidthSample> centred{{0.0, 3.0, 0.0}, {0.5, 2.0, 0.0}};
  const std::vector<ShiftRange> around = lateral_shift_ranges(centred, 1.0);
  ASSERT_EQ(around.size(), 1u);
  EXPECT_DOUBLE_EQ(around[0].lo, -0.5);
  EXPECT_DOUBLE_EQ(around[0].hi, 0.5);
  EXPECT_DOUBLE_EQ(around[0].nearest(0.0), 0.0);

  // An obstacle on the route: the free interval 1.2 m wide, its centre 0.9 m to the right.
  const std::vector<WidthSample> beside{{0.0, 3.0, 0.0}, {0.5, 1.2, -0.9}, {1.0, 3.0, 0.0}};
  const std::vector<ShiftRange> right = lateral_shift_ranges(beside, 1.0);
  ASSERT_EQ(right.size(), 1u);
  EXPECT_DOUBLE_EQ(right[0].lo, -1.0);
  EXPECT_DOUBLE_EQ(right[0].hi, -0.8);
  EXPECT_FALSE(right[0].contains(0.0));
  EXPECT_DOUBLE_EQ(right[0].nearest(0.0), -0.8);
  EXPECT_DOUBLE_EQ(right[0].nearest(-2.0), -1.0);

  // Free intervals to either side that no one 1 m formation fits.
  const std::vector<WidthSample> zigzag{{0.0, 1.2, -0.9}, {0.5, 1.2, 0.9}};
  EXPECT_TRUE(lateral_shift_ranges(zigzag, 1.0).empty());
  EXPECT_TRUE(lateral_shift_ranges(centred, 3.5).empty());  // wider than the narrowest
  EXPECT_TRUE(lateral_shift_ranges({}, 1.0).empty());
  const std::vector<WidthSample> bad{{0.0, 3.0, std::nan("")}};
  EXPECT_TRUE(lateral_shift_ranges(bad, 1.0).empty());
  EXPECT_TRUE(lateral_shift_ranges(centred, std::nan("")).empty());
}

// An obstacle on the route with room each side (free runs [-1.5, -0.2] and [0.3, 1.5]) and,
// further on, a box on the right (free [-0.4, 1.5]): the side that holds the formation at every
// sample, not the run each sample would take on its own (the one around the route, then the
// wider). Between the two sides at the obstacle nothing fits: two ranges, or one past the box.
TEST(LateralShiftRanges, KeepTheSideOfAnObstacleOnTheRouteThatHoldsEverySample) {
  WidthSample obstacle{0.0, 1.3, -0.85};
  obstacle.free = {{-1.5, -0.2}, {0.3, 1.5}};
  const WidthSample box{0.5, 1.9, 0.55};
  const std::vector<WidthSample> profile{obstacle, box};
  const std::vector<ShiftRange> one = lateral_shift_ranges(profile, 0.5);
  ASSERT_EQ(one.size(), 1u);
  EXPECT_DOUBLE_EQ(one[0].lo, 0.55);  // left of the obstacle: 0.3 + 0.25
  EXPECT_DOUBLE_EQ(one[0].hi, 1.25);
  // The obstacle's interval alone (its wider run, right of it) and the box's do not line up.
  EXPECT_TRUE(lateral_shift_ranges(std::vector<WidthSample>{{0.0, 1.3, -0.85}, box}, 0.5).empty());

  // Coming up to the obstacle (free [-1.5, 1.5] before it): a range each side of it.
  const WidthSample before{-0.5, 3.0, 0.0};
  const std::vector<ShiftRange> each_side =
      lateral_shift_ranges(std::vector{before, obstacle}, 0.5);
  ASSERT_EQ(each_side.size(), 2u);
  EXPECT_DOUBLE_EQ(each_side[0].lo, -1.25);
  EXPECT_DOUBLE_EQ(each_side[0].hi, -0.45);
  EXPECT_DOUBLE_EQ(each_side[1].lo, 0.55);
  EXPECT_DOUBLE_EQ(each_side[1].hi, 1.25);
  WidthSample non_finite = obstacle;
  non_finite.free[1].hi = std::nan("");
  EXPECT_TRUE(lateral_shift_ranges(std::vector{before, non_finite}, 0.5).empty());
  // On its own the obstacle's sample, its route point blocked, says nothing of which side the
  // formation gets to: none.
  EXPECT_TRUE(lateral_shift_ranges(std::vector{obstacle}, 0.5).empty());
  // Runs out of order or inverted are refused.
  WidthSample unordered = obstacle;
  std::swap(unordered.free[0], unordered.free[1]);
  EXPECT_TRUE(lateral_shift_ranges(std::vector{before, unordered}, 0.5).empty());
  WidthSample inverted = obstacle;
  inverted.free[1] = {1.5, 0.3};
  EXPECT_TRUE(lateral_shift_ranges(std::vector{before, inverted}, 0.5).empty());
}

// A corridor beside the route behind a wall (free [1.0, 2.5] at every sample), the route's own
// narrowing to 0.8 m ahead: the formation 1 m wide fits the corridor at every sample but never
// gets there, so no shift fits (it narrows instead of being shifted through the wall). Through
// an opening in the wall, seen ahead or behind, it does get there.
TEST(LateralShiftRanges, ARunBehindAWallIsNotGotTo) {
  const std::vector<WidthSample> beside_a_wall{{0.0, 2.0, -0.5, {{-1.5, 0.5}, {1.0, 2.5}}},
                                               {0.5, 0.8, 0.1, {{-0.3, 0.5}, {1.0, 2.5}}}};
  EXPECT_TRUE(lateral_shift_ranges(beside_a_wall, 1.0).empty());
  for (const std::vector<WidthSample>& opening :
       {std::vector<WidthSample>{{0.0, 2.0, -0.5, {{-1.5, 0.5}, {1.0, 2.5}}},
                                 {0.5, 3.5, 0.25, {{-1.5, 2.0}}},
                                 {1.0, 0.8, 0.1, {{-0.3, 0.5}, {1.0, 2.5}}}},
        std::vector<WidthSample>{{0.0, 3.5, 0.25, {{-1.5, 2.0}}},
                                 {0.5, 0.8, 0.1, {{-0.3, 0.5}, {1.0, 2.5}}}}}) {
    const std::vector<ShiftRange> through = lateral_shift_ranges(opening, 1.0);
    ASSERT_EQ(through.size(), 1u);
    EXPECT_DOUBLE_EQ(through[0].lo, 1.5);
    EXPECT_DOUBLE_EQ(through[0].hi, 1.5);
  }
  // An obstacle on the route ([-0.2, 0.2]) where the corridor behind the wall ([1.2, 2.5]) is the
  // widest run: the ranges are beside the obstacle, none behind the wall.
  const std::vector<WidthSample> widest_behind{
      {0.0, 1.3, 1.85, {{-1.0, -0.2}, {0.2, 0.9}, {1.2, 2.5}}},
      {0.5, 1.9, -0.05, {{-1.0, 0.9}, {1.2, 2.5}}}};
  const std::vector<ShiftRange> beside = lateral_shift_ranges(widest_behind, 0.6);
  ASSERT_EQ(beside.size(), 2u);
  EXPECT_DOUBLE_EQ(beside[0].lo, -0.7);
  EXPECT_DOUBLE_EQ(beside[0].hi, -0.5);
  EXPECT_DOUBLE_EQ(beside[1].lo, 0.5);
  EXPECT_DOUBLE_EQ(beside[1].hi, 0.6);
}

// An obstacle on the route ([-0.3, 0.3] blocked) with room for the formation each side: from a
// shift left of it only the left range is on its side; from one on the route (its centre in the
// obstacle's way) both are; without side_of both.
TEST(LateralShiftRanges, OnTheSideOfAShiftOnlyThoseItNeedNotCrossAnObstacleFor) {
  const WidthSample before{-0.5, 4.0, 0.0};
  WidthSample obstacle{0.0, 1.7, -1.15};
  obstacle.free = {{-2.0, -0.3}, {0.3, 1.5}};
  const std::vector<WidthSample> profile{before, obstacle};
  ASSERT_EQ(lateral_shift_ranges(profile, 1.0).size(), 2u);
  const std::vector<ShiftRange> left = lateral_shift_ranges(profile, 1.0, 0.9);
  ASSERT_EQ(left.size(), 1u);
  EXPECT_DOUBLE_EQ(left[0].lo, 0.8);
  EXPECT_DOUBLE_EQ(left[0].hi, 1.0);
  const std::vector<ShiftRange> right = lateral_shift_ranges(profile, 1.0, -1.0);
  ASSERT_EQ(right.size(), 1u);
  EXPECT_DOUBLE_EQ(right[0].hi, -0.8);
  EXPECT_EQ(lateral_shift_ranges(profile, 1.0, 0.0).size(), 2u);
}

}  // namespace
}  // namespace react::formation
