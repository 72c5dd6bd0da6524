#include "react/inspect/rate_meter.hpp"

#include <gtest/gtest.h>

namespace react::inspect {
namespace {

constexpr TimeNs kMs = 1'000'000;

TEST(RateMeter, MeasuresRateAndPeriodPerKeyAndOverall) {
  RateMeter meter(0);
  // Robot 1 every 100 ms, robot 2 every 50 ms, over one second.
  for (TimeNs t = 0; t < 1000 * kMs; t += 50 * kMs) {
    if (t % (100 * kMs) == 0) meter.record(1, t + 1 * kMs);
    meter.record(2, t + 2 * kMs);
  }
  const RateReport report = meter.take(1000 * kMs);
  EXPECT_DOUBLE_EQ(report.window_s, 1.0);

  const RateStats& one = report.per_key.at(1);
  EXPECT_EQ(one.samples, 10U);
  EXPECT_DOUBLE_EQ(one.rate_hz, 10.0);
  EXPECT_DOUBLE_EQ(*one.min_period_s, 0.1);
  EXPECT_DOUBLE_EQ(*one.max_period_s, 0.1);
  EXPECT_DOUBLE_EQ(*one.mean_period_s, 0.1);

  const RateStats& two = report.per_key.at(2);
  EXPECT_EQ(two.samples, 20U);
  EXPECT_DOUBLE_EQ(two.rate_hz, 20.0);
  EXPECT_DOUBLE_EQ(*two.mean_period_s, 0.05);

  EXPECT_EQ(report.overall.samples, 30U);
  EXPECT_DOUBLE_EQ(report.overall.rate_hz, 30.0);
  EXPECT_DOUBLE_EQ(*report.overall.min_period_s, 0.001);  // robot 1, then robot 2 1 ms later
  EXPECT_DOUBLE_EQ(*report.overall.max_period_s, 0.05);   // robot 2 to robot 2, none between
}

TEST(RateMeter, APeriodSpanningTwoWindowsCountsInTheSecond) {
  RateMeter meter(0);
  meter.record(1, 900 * kMs);
  RateReport first = meter.take(1000 * kMs);
  EXPECT_EQ(first.per_key.at(1).samples, 1U);
  EXPECT_FALSE(first.per_key.at(1).mean_period_s.has_value());

  meter.record(1, 1200 * kMs);
  const RateReport second = meter.take(2000 * kMs);
  EXPECT_EQ(second.per_key.at(1).samples, 1U);
  EXPECT_DOUBLE_EQ(*second.per_key.at(1).mean_period_s, 0.3);
}

TEST(RateMeter, ASilentRobotStaysInTheReportWithNoSamples) {
  RateMeter meter(0);
  meter.record(4, 10 * kMs);
  meter.record(5, 20 * kMs);
  (void)meter.take(500 * kMs);
  meter.record(5, 600 * kMs);
  const RateReport report = meter.take(1000 * kMs);
  ASSERT_EQ(report.per_key.count(4), 1U);
  EXPECT_EQ(report.per_key.at(4).samples, 0U);
  EXPECT_DOUBLE_EQ(report.per_key.at(4).rate_hz, 0.0);
  EXPECT_FALSE(report.per_key.at(4).min_period_s.has_value());
  EXPECT_DOUBLE_EQ(report.window_s, 0.5);
  EXPECT_DOUBLE_EQ(report.per_key.at(5).rate_hz, 2.0);
}

TEST(RateMeter, AnOutOfOrderArrivalNeverMakesANegativePeriod) {
  RateMeter meter(0);
  meter.record(1, 100 * kMs);
  meter.record(1, 90 * kMs);
  meter.record(1, 200 * kMs);
  const RateStats stats = meter.take(1000 * kMs).per_key.at(1);
  EXPECT_GE(*stats.min_period_s, 0.0);
  EXPECT_DOUBLE_EQ(*stats.max_period_s, 0.1);
}

TEST(FormatReport, ShowsRobotsOnlyForKeyedTopics) {
  RateMeter meter(0);
  meter.record(1, 100 * kMs);
  meter.record(1, 300 * kMs);
  const RateReport report = meter.take(1000 * kMs);
  EXPECT_EQ(format_report(report, true),
            "window 1.000 s: 2 samples 2.00 Hz period min 200.0 ms max 200.0 ms mean 200.0 ms\n"
            "  robot 1: 2 samples 2.00 Hz period min 200.0 ms max 200.0 ms mean 200.0 ms");
  EXPECT_EQ(format_report(report, false),
            "window 1.000 s: 2 samples 2.00 Hz period min 200.0 ms max 200.0 ms mean 200.0 ms");
  EXPECT_EQ(format_report(RateMeter(0).take(1000 * kMs), false),
            "window 1.000 s: 0 samples 0.00 Hz period -");
}

}  // namespace
}  // namespace react::inspect
