#pragma once

#include <string>
#include <string_view>

#include "react/core/result.hpp"

// The outcome of a formation-structure computation: a value or an error that says why not. The
// structure generation never throws on bad input and never crashes; it returns an Error.
namespace react::formation {

// What went wrong.
enum class ErrorCode {
  kInvalidArgument,  // a non-finite, negative or otherwise malformed input or option
  kNoRobots,         // the number of robots is zero (or negative)
  kTooNarrow,        // the navigable width does not hold even a single column
};

// "invalid_argument", "no_robots" or "too_narrow".
std::string_view to_string(ErrorCode code);

struct Error {
  ErrorCode code = ErrorCode::kInvalidArgument;
  std::string message;  // names the offending input and its value

  bool operator==(const Error&) const = default;
};

// Either a T or an Error.
template <typename T>
using Result = react::Result<T, Error>;

}  // namespace react::formation
