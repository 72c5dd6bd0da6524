#pragma once

#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <variant>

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

// Either a T or an Error (std::expected is C++23; GCC 12 has none).
template <typename T>
class Result {
 public:
  Result(T value) : storage_(std::move(value)) {}      // NOLINT(google-explicit-constructor)
  Result(Error error) : storage_(std::move(error)) {}  // NOLINT(google-explicit-constructor)

  bool ok() const { return storage_.index() == 0; }
  explicit operator bool() const { return ok(); }

  // The value; throws std::logic_error (carrying the error message) if there is none.
  const T& value() const& {
    check();
    return std::get<0>(storage_);
  }
  T&& value() && {
    check();
    return std::get<0>(std::move(storage_));
  }
  const T& operator*() const& { return value(); }
  const T* operator->() const { return &value(); }

  // The error; throws std::logic_error if the result holds a value.
  const Error& error() const {
    if (ok()) {
      throw std::logic_error("react::formation::Result::error() called on a value");
    }
    return std::get<1>(storage_);
  }

 private:
  void check() const {
    if (!ok()) {
      throw std::logic_error("react::formation::Result::value() called on an error: " +
                             std::get<1>(storage_).message);
    }
  }

  std::variant<T, Error> storage_;
};

}  // namespace react::formation
