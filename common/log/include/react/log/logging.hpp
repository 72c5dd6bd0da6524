#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "react/core/time.hpp"

// Logging goes through spdlog's default logger; this header only configures it and offers a
// rate limiter for messages that could otherwise flood (rejected DDS samples, CAN errors).
namespace react::log {

// The names accepted by --log-level, most verbose first.
inline constexpr std::string_view kLevelNames = "trace, debug, info, warn, error, critical, off";

// Makes the default logger write to stderr (stdout carries results), sets its level from its
// name (one of kLevelNames) and a pattern that names the process. glog's lines (Ceres') go to it
// one level below theirs (a WARNING is a debug line), not to stderr or log files
// (log_test.cpp: Configure.GlogLinesGoToTheLoggerOneLevelDown). Returns false (and leaves the
// logger as it was) if the name is unknown.
bool configure(std::string_view level_name, std::string_view process_name = {});

// Lets one message through per `interval` and counts the ones it held back, so a log line can
// say how many were suppressed. Pure: the caller supplies the time.
class RateLimiter {
 public:
  explicit RateLimiter(TimeNs interval) : interval_(interval) {}

  // Returns the number of messages suppressed since the last one let through, or nullopt if
  // this one is to be suppressed.
  std::optional<std::uint64_t> allow(TimeNs now);

 private:
  TimeNs interval_;
  std::optional<TimeNs> last_;
  std::uint64_t suppressed_ = 0;
};

}  // namespace react::log
