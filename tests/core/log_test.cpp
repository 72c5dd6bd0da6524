#include <glog/logging.h>
#include <gtest/gtest.h>
#include <spdlog/sinks/ringbuffer_sink.h>
#include <spdlog/spdlog.h>

#include <memory>
#include <string>
#include <vector>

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

TEST(Configure, GlogLinesGoToTheLoggerOneLevelDown) {
  ASSERT_TRUE(configure("trace", "test"));
  const auto ring = std::make_shared<spdlog::sinks::ringbuffer_sink_mt>(8);
  ring->set_pattern("%l %v");
  spdlog::default_logger()->sinks().push_back(ring);
  LOG(WARNING) << "a line search warning";
  LOG(ERROR) << "a solver error";
  const std::vector<std::string> lines = ring->last_formatted();
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines[0].rfind("debug ", 0), 0u) << lines[0];
  EXPECT_NE(lines[0].find("log_test.cpp:"), std::string::npos) << lines[0];
  EXPECT_NE(lines[0].find("a line search warning"), std::string::npos) << lines[0];
  EXPECT_EQ(lines[1].rfind("warning ", 0), 0u) << lines[1];
  EXPECT_NE(lines[1].find("a solver error"), std::string::npos) << lines[1];
  spdlog::default_logger()->sinks().pop_back();
}

}  // namespace
}  // namespace react::log
