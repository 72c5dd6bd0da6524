#pragma once

// Internal to react_config: range checks for MapReader::required / optional. A check is any
// callable taking the decoded value and returning std::nullopt if it is acceptable, else the
// message ("must be > 0, got -1").

#include <array>
#include <charconv>
#include <filesystem>
#include <optional>
#include <string>
#include <system_error>
#include <type_traits>

namespace react::config::detail {

// Integers as integers, floating point in the shortest form that reads back exactly.
template <class V>
std::string format_number(V value) {
  if constexpr (std::is_integral_v<V>) {
    return std::to_string(value);
  } else {
    std::array<char, 32> buffer{};
    const auto result =
        std::to_chars(buffer.data(), buffer.data() + buffer.size(), static_cast<double>(value));
    return std::string(buffer.data(), result.ptr);
  }
}

struct NoCheck {
  template <class V>
  std::optional<std::string> operator()(const V& /*value*/) const {
    return std::nullopt;
  }
};

template <class B>
struct GreaterThan {
  B bound;
  template <class V>
  std::optional<std::string> operator()(const V& value) const {
    if (value > bound) {
      return std::nullopt;
    }
    return "must be > " + format_number(bound) + ", got " + format_number(value);
  }
};

template <class B>
struct AtLeast {
  B bound;
  template <class V>
  std::optional<std::string> operator()(const V& value) const {
    if (value >= bound) {
      return std::nullopt;
    }
    return "must be >= " + format_number(bound) + ", got " + format_number(value);
  }
};

template <class B>
struct OpenInterval {
  B low;
  B high;
  template <class V>
  std::optional<std::string> operator()(const V& value) const {
    if (value > low && value < high) {
      return std::nullopt;
    }
    return "must be in (" + format_number(low) + ", " + format_number(high) + "), got " +
           format_number(value);
  }
};

template <class B>
struct ClosedInterval {
  B low;
  B high;
  template <class V>
  std::optional<std::string> operator()(const V& value) const {
    if (value >= low && value <= high) {
      return std::nullopt;
    }
    return "must be in [" + format_number(low) + ", " + format_number(high) + "], got " +
           format_number(value);
  }
};

// value > bound
template <class B>
GreaterThan<B> greater_than(B bound) {
  return {bound};
}
// value >= bound
template <class B>
AtLeast<B> at_least(B bound) {
  return {bound};
}
// low < value < high
template <class B>
OpenInterval<B> in_open(B low, B high) {
  return {low, high};
}
// low <= value <= high
template <class B>
ClosedInterval<B> in_closed(B low, B high) {
  return {low, high};
}

// A string that is not empty.
struct NotEmpty {
  std::optional<std::string> operator()(const std::string& value) const {
    if (!value.empty()) {
      return std::nullopt;
    }
    return "must not be empty";
  }
};

inline NotEmpty not_empty() { return {}; }

// A path naming an existing regular file, or (directory) an existing directory.
struct ExistingPath {
  bool directory = false;
  std::optional<std::string> operator()(const std::filesystem::path& path) const {
    std::error_code error;
    const bool is_kind = directory ? std::filesystem::is_directory(path, error)
                                   : std::filesystem::is_regular_file(path, error);
    if (is_kind) {
      return std::nullopt;
    }
    const char* kind = directory ? "directory" : "file";
    if (std::filesystem::exists(path, error)) {
      return std::string(directory ? "not a directory: " : "not a regular file: ") + path.string();
    }
    return std::string(kind) + " does not exist: " + path.string();
  }
};

inline ExistingPath existing_file() { return {false}; }
inline ExistingPath existing_directory() { return {true}; }

}  // namespace react::config::detail
