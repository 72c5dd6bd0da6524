#pragma once

#include <array>
#include <charconv>
#include <string>

#include "react/core/result.hpp"

// Error messages of react_vehicle: "vehicle: <what>: <rule>, got <value>".
namespace react::vehicle::detail {

// Shortest round-trip text of a double (to_chars), e.g. "0.15", "nan", "-inf".
inline std::string format(double value) {
  std::array<char, 32> buffer{};
  const auto result = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value);
  return std::string(buffer.data(), result.ptr);
}

inline react::Error invalid(const std::string& what, const std::string& rule, double value) {
  return react::Error{"vehicle: " + what + " " + rule + ", got " + format(value)};
}

}  // namespace react::vehicle::detail
