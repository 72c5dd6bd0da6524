#pragma once

#include <string>
#include <utility>
#include <variant>

namespace react {

// What went wrong, in words that name the input and the rule it broke.
struct Error {
  std::string message;
};

// A value or an Error: the return type of pure algorithm entry points that can refuse their
// input (Ceres style: no exceptions for bad input, a clear reason instead).
template <class T>
class Result {
 public:
  Result(T value) : state_(std::move(value)) {}      // NOLINT: implicit by design
  Result(Error error) : state_(std::move(error)) {}  // NOLINT: implicit by design

  bool ok() const { return std::holds_alternative<T>(state_); }
  explicit operator bool() const { return ok(); }

  const T& value() const& { return std::get<T>(state_); }
  T& value() & { return std::get<T>(state_); }
  T&& value() && { return std::get<T>(std::move(state_)); }
  const T& operator*() const& { return value(); }
  const T* operator->() const { return &value(); }

  // The error message; empty when ok().
  const std::string& error() const {
    static const std::string kNone;
    return ok() ? kNone : std::get<Error>(state_).message;
  }

 private:
  std::variant<T, Error> state_;
};

}  // namespace react
