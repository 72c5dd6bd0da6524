#include "react/formation/result.hpp"

namespace react::formation {

std::string_view to_string(ErrorCode code) {
  switch (code) {
    case ErrorCode::kInvalidArgument:
      return "invalid_argument";
    case ErrorCode::kNoRobots:
      return "no_robots";
    case ErrorCode::kTooNarrow:
      return "too_narrow";
  }
  return "invalid";
}

}  // namespace react::formation
