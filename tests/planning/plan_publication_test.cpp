// PlanPublication: which new plans go on react/trajectory (send on delta).

#include "react/planning/plan_publication.hpp"

#include <gtest/gtest.h>

#include <limits>

namespace react::planning {
namespace {

constexpr TimeNs kCycle = 50'000'000;  // 20 Hz

// Along +x at 0.3 m/s from (x0, y), 4 s, starting at `start`; seq `seq`.
PlannedTrajectory road(std::uint64_t seq, TimeNs start, double x0, double y = 0.0,
                       std::uint32_t formation = 1) {
  QuinticPiece piece;
  piece.duration = 4.0;
  piece.coefficients.col(0) = Eigen::Vector2d(x0, y);
  piece.coefficients.col(1) = Eigen::Vector2d(0.3, 0.0);
  PlannedTrajectory t;
  t.seq = seq;
  t.start_time = start;
  t.formation_id = formation;
  t.pieces = {piece};
  return t;
}

PlanPublication publication(const PlanPublicationOptions& options = {}) {
  Result<PlanPublication> created = PlanPublication::create(options);
  EXPECT_TRUE(created.ok());
  return std::move(created).value();
}

TEST(PlanPublication, RefusesBadOptions) {
  PlanPublicationOptions bad;
  bad.tolerance_m = -0.01;
  EXPECT_FALSE(PlanPublication::create(bad).ok());
  bad = {};
  bad.window_s = 0.0;
  EXPECT_FALSE(PlanPublication::create(bad).ok());
  bad = {};
  bad.max_interval_s = std::numeric_limits<double>::infinity();
  ASSERT_FALSE(validate(bad).ok());
  EXPECT_EQ(validate(bad).error().message,
            "plan publication: max_interval_s must be finite and > 0, got inf");
}

TEST(PlanPublication, SendsWhatLeavesTheLastOneSentAndKeepsTheRest) {
  PlanPublication p = publication();  // 0.02 m over 1.5 s, at least every 0.15 s
  EXPECT_EQ(p.deviation(road(1, 0, 0.0), 0), std::numeric_limits<double>::infinity());
  EXPECT_TRUE(p.offer(road(1, 0, 0.0), 0));  // the first one
  // The same motion replanned a cycle later (what the robot follows anyway): kept.
  EXPECT_NEAR(p.deviation(road(2, kCycle, 0.015), kCycle), 0.0, 1e-12);
  EXPECT_FALSE(p.offer(road(2, kCycle, 0.015), kCycle));
  // 1.5 cm to the side: within 2 cm, kept; 3 cm: sent, and it is the last one sent.
  EXPECT_NEAR(p.deviation(road(3, 2 * kCycle, 0.03, 0.015), 2 * kCycle), 0.015, 1e-12);
  EXPECT_FALSE(p.offer(road(3, 2 * kCycle, 0.03, 0.015), 2 * kCycle));
  EXPECT_TRUE(p.offer(road(4, 2 * kCycle, 0.03, 0.03), 2 * kCycle));
  EXPECT_EQ(p.last_sent()->seq, 4U);
  // The same plan again (a kept previous plan, its seq) is never sent again, nor an older one.
  EXPECT_FALSE(p.offer(road(4, 2 * kCycle, 0.03, 0.5), 3 * kCycle));
  EXPECT_FALSE(p.offer(road(3, 2 * kCycle, 0.03, 0.5), 3 * kCycle));
  // Within tolerance but 0.15 s after the last send: sent.
  EXPECT_FALSE(p.offer(road(5, 4 * kCycle, 0.06, 0.03), 4 * kCycle));
  EXPECT_TRUE(p.offer(road(6, 5 * kCycle, 0.075, 0.03), 5 * kCycle));
  // A new formation: sent at once.
  EXPECT_TRUE(p.offer(road(7, 6 * kCycle, 0.09, 0.03, 2), 6 * kCycle));
}

TEST(PlanPublication, ComparesOverTheWindowOnly) {
  // Diverging 0.01 m/s sideways: 1.5 cm at 1.5 s, 3.5 cm at the plan's end (3.5 s).
  PlanPublication p = publication();
  ASSERT_TRUE(p.offer(road(1, 0, 0.0), 0));
  PlannedTrajectory diverging = road(2, kCycle, 0.015);
  diverging.pieces[0].coefficients.col(1).y() = 0.01;
  EXPECT_NEAR(p.deviation(diverging, kCycle), 0.015, 1e-9);
  EXPECT_FALSE(p.offer(diverging, kCycle));
  PlanPublicationOptions whole;
  whole.window_s = 3.5;
  PlanPublication q = publication(whole);
  ASSERT_TRUE(q.offer(road(1, 0, 0.0), 0));
  EXPECT_NEAR(q.deviation(diverging, kCycle), 0.035, 1e-9);
  EXPECT_TRUE(q.offer(diverging, kCycle));
}

TEST(PlanPublication, ToleranceZeroSendsEveryNewPlan) {
  PlanPublicationOptions every;
  every.tolerance_m = 0.0;
  PlanPublication p = publication(every);
  for (std::uint64_t k = 1; k <= 5; ++k) {
    const auto now = static_cast<TimeNs>(k) * kCycle;
    EXPECT_TRUE(p.offer(road(k, now, 0.3 * static_cast<double>(k) * 0.05), now)) << k;
    EXPECT_FALSE(p.offer(road(k, now, 0.0), now)) << k;  // the kept one
  }
}

}  // namespace
}  // namespace react::planning
