#include "react/canopen/scaling.hpp"

#include <cmath>
#include <limits>
#include <string>

namespace react::canopen {
namespace {

Result<bool> positive(double value, const char* name) {
  if (std::isfinite(value) && value > 0.0) return true;
  return react::Error{std::string(name) + " must be finite and > 0, got " + std::to_string(value)};
}

}  // namespace

Result<bool> validate(const TractionScaling& scaling) {
  if (auto ok = positive(scaling.wheel_radius, "wheel_radius"); !ok) return ok;
  if (auto ok = positive(scaling.gear_ratio, "gear_ratio"); !ok) return ok;
  return positive(scaling.counts_per_radian, "traction counts_per_radian");
}

Result<bool> validate(const SteeringScaling& scaling) {
  return positive(scaling.counts_per_radian, "steering counts_per_radian");
}

std::int32_t to_counts_i32(double counts) {
  constexpr double kMax = std::numeric_limits<std::int32_t>::max();
  constexpr double kMin = std::numeric_limits<std::int32_t>::min();
  if (std::isnan(counts)) return 0;
  const double rounded = std::nearbyint(counts);
  if (rounded >= kMax) return std::numeric_limits<std::int32_t>::max();
  if (rounded <= kMin) return std::numeric_limits<std::int32_t>::min();
  return static_cast<std::int32_t>(rounded);
}

std::uint32_t to_counts_u32(double counts) {
  constexpr double kMax = std::numeric_limits<std::uint32_t>::max();
  if (std::isnan(counts) || counts <= 0.0) return 0;
  const double rounded = std::nearbyint(counts);
  if (rounded >= kMax) return std::numeric_limits<std::uint32_t>::max();
  return static_cast<std::uint32_t>(rounded);
}

}  // namespace react::canopen
