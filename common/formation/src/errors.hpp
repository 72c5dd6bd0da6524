#pragma once

// Internal: how the structure-generation code words its errors.

#include <sstream>
#include <string>
#include <utility>

#include "react/formation/result.hpp"

namespace react::formation::detail {

// A number as the user wrote it (shortest round-trip-ish form, no trailing zeros).
inline std::string format(double value) {
  std::ostringstream stream;
  stream << value;
  return stream.str();
}

inline Error invalid(std::string message) {
  return Error{ErrorCode::kInvalidArgument, std::move(message)};
}

}  // namespace react::formation::detail
