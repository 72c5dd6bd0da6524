#include <gtest/gtest.h>

#include "react/log/logging.hpp"

namespace react::log {
namespace {

TEST(RateLimiter, LetsOneThroughPerIntervalAndCountsTheRest) {
  RateLimiter limiter(100);
  EXPECT_EQ(limiter.allow(0), 0U);
  EXPECT_FALSE(limiter.allow(10).has_value());
  EXPECT_FALSE(limiter.allow(99).has_value());
  EXPECT_EQ(limiter.allow(100), 2U);  // two were held back since the last one
  EXPECT_EQ(limiter.allow(500), 0U);
}

TEST(Configure, AcceptsKnownLevelsAndRefusesOthers) {
  EXPECT_TRUE(configure("debug", "test"));
  EXPECT_TRUE(configure("off"));
  EXPECT_TRUE(configure("info"));
  EXPECT_FALSE(configure("verbose"));
  EXPECT_FALSE(configure(""));
}

}  // namespace
}  // namespace react::log
