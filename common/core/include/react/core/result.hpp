#pragma once

#include <stdexcept>
#include <string>
#include <utility>
#include <variant>

namespace react {

// What went wrong, in words that name the input and the rule it broke.
struct Error {
  std::string message;

  bool operator==(const Error&) const = default;
};

// A value or an error: the return type of pure algorithm entry points that can refuse their
// input (Ceres style: no exceptions for bad input, a clear reason instead). std::expected is
// C++23, which GCC 12 lacks. `E` must have a `message` string; libraries with error codes use
// their own E (e.g. react::formation::Error).
template <class T, class E = Error>
class Result {
 public:
  Result(T value) : state_(std::move(value)) {}  // NOLINT(google-explicit-constructor)
  Result(E error) : state_(std::move(error)) {}  // NOLINT(google-explicit-constructor)

  bool ok() const { return state_.index() == 0; }
  explicit operator bool() const { return ok(); }

  // The value; throws std::logic_error carrying the error message if there is none (a
  // programming error: check ok() first).
  const T& value() const& {
    check();
    return std::get<0>(state_);
  }
  T& value() & {
    check();
    return std::get<0>(state_);
  }
  T&& value() && {
    check();
    return std::get<0>(std::move(state_));
  }
  const T& operator*() const& { return value(); }
  const T* operator->() const { return &value(); }

  // The error; throws std::logic_error if the result holds a value.
  const E& error() const {
    if (ok()) throw std::logic_error("react::Result::error() called on a value");
    return std::get<1>(state_);
  }

 private:
  void check() const {
    if (!ok()) {
      throw std::logic_error("react::Result::value() called on an error: " +
                             std::get<1>(state_).message);
    }
  }

  std::variant<T, E> state_;
};

}  // namespace react
