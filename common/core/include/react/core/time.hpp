#pragma once

#include <cstdint>

namespace react {

// Every stamp is int64 nanoseconds of one clock (system time; DESIGN.md "Time and frames").
using TimeNs = std::int64_t;

constexpr TimeNs kNanosecondsPerSecond = 1'000'000'000;

constexpr double to_seconds(TimeNs ns) { return static_cast<double>(ns) * 1e-9; }
constexpr TimeNs from_seconds(double s) { return static_cast<TimeNs>(s * 1e9); }

}  // namespace react
