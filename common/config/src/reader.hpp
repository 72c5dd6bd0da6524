#pragma once

// Internal to react_config: a thin layer over yaml-cpp that knows the file name and the key path
// of every value, so that each loader reads like a list of fields and every error names the file,
// the key path and what was expected (see react/config/error.hpp for the format).

#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <initializer_list>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include "checks.hpp"
#include "react/config/error.hpp"
#include "react/core/geometry.hpp"

namespace react::config::detail {

// Where a document came from.
struct Source {
  std::string name;                // names the file in messages
  std::filesystem::path base_dir;  // relative paths inside the document resolve against it
};

// A parsed YAML document with exactly one top-level value.
struct Document {
  Source source;
  YAML::Node root;
};

// Reads and parses `file`; relative paths inside resolve against its directory.
// Throws ConfigError (cannot open file, invalid YAML, not exactly one document).
Document read_document(const std::filesystem::path& file);
// Parses text; relative paths inside resolve against the current directory.
Document parse_document(std::string_view yaml, std::string_view source_name);

// "map", "sequence", "null" or the scalar quoted ('abc', truncated if long).
std::string describe(const YAML::Node& node);

// Resolves `path` against `base_dir` (absolute paths are kept), lexically normalised.
std::filesystem::path resolve_path(const std::filesystem::path& base_dir,
                                   const std::filesystem::path& path);

// "a or b", "a, b or c".
std::string alternatives(const std::vector<std::string_view>& names);

class MapReader;

// One YAML value and its key path.
class ValueReader {
 public:
  ValueReader(const Source& source, YAML::Node node, std::string path, YAML::Mark mark);

  const std::string& path() const { return path_; }
  const Source& source() const { return *source_; }

  // Throws ConfigError about this value.
  [[noreturn]] void fail(const std::string& message) const;

  std::string as_string() const;    // any scalar
  double as_number() const;         // finite
  std::int64_t as_integer() const;  // no fraction, fits in 64 bits
  bool as_bool() const;             // true or false
  // A sequence of two numbers; `shape` names them in messages ("[x, y]", "[w, h]").
  Eigen::Vector2d as_vector2(std::string_view shape = "[x, y]") const;
  Pose2 as_pose(std::string_view shape = "[x, y, theta]") const;
  // A non-empty string, resolved against the document's directory.
  std::filesystem::path as_path() const;
  MapReader as_map() const;
  // A sequence with min_size..max_size elements.
  std::vector<ValueReader> as_sequence(std::size_t min_size = 0,
                                       std::size_t max_size = SIZE_MAX) const;

  // A string that must be one of `names`.
  template <class E>
  E as_enum(std::initializer_list<std::pair<std::string_view, E>> names) const {
    const std::string text = as_string();
    std::vector<std::string_view> accepted;
    for (const auto& [name, value] : names) {
      if (text == name) {
        return value;
      }
      accepted.push_back(name);
    }
    fail("expected " + alternatives(accepted) + ", got " + describe(node_));
  }

 private:
  std::string scalar_for_number(std::string_view expected) const;

  const Source* source_;
  YAML::Node node_;
  std::string path_;
  YAML::Mark mark_;
};

// Decodes `value` into `out` after `check` accepted it; integers are checked as int64 before they
// are narrowed to T.
template <class T, class Check>
void read_value(const ValueReader& value, T& out, const Check& check) {
  const auto apply = [&](const auto& decoded) {
    if (std::optional<std::string> problem = check(decoded)) {
      value.fail(*problem);
    }
  };
  if constexpr (std::is_same_v<T, bool>) {
    const bool decoded = value.as_bool();
    apply(decoded);
    out = decoded;
  } else if constexpr (std::is_integral_v<T>) {
    const std::int64_t decoded = value.as_integer();
    apply(decoded);
    if (!std::in_range<T>(decoded)) {
      value.fail("must be in [" + format_number(std::numeric_limits<T>::min()) + ", " +
                 format_number(std::numeric_limits<T>::max()) + "], got " + format_number(decoded));
    }
    out = static_cast<T>(decoded);
  } else if constexpr (std::is_floating_point_v<T>) {
    const double decoded = value.as_number();
    apply(decoded);
    out = static_cast<T>(decoded);
  } else if constexpr (std::is_same_v<T, std::string>) {
    std::string decoded = value.as_string();
    apply(decoded);
    out = std::move(decoded);
  } else if constexpr (std::is_same_v<T, std::filesystem::path>) {
    std::filesystem::path decoded = value.as_path();
    apply(decoded);
    out = std::move(decoded);
  } else if constexpr (std::is_same_v<T, Eigen::Vector2d>) {
    const Eigen::Vector2d decoded = value.as_vector2();
    apply(decoded);
    out = decoded;
  } else if constexpr (std::is_same_v<T, Pose2>) {
    const Pose2 decoded = value.as_pose();
    apply(decoded);
    out = decoded;
  } else {
    static_assert(!sizeof(T), "read_value: unsupported type");
  }
}

// A YAML map and its key path. Every key a loader asks for (present or not) becomes a known key;
// finish() rejects the others, so a typo cannot pass silently. Duplicate keys are rejected when
// the reader is made.
class MapReader {
 public:
  MapReader(const Source& source, YAML::Node node, std::string path, YAML::Mark mark);

  const std::string& path() const { return path_; }
  // The key path of `key` inside this map.
  std::string path_of(std::string_view key) const;

  // Reads the value of `key` into `out`; throws if it is missing or does not pass `check`.
  template <class T, class Check = NoCheck>
  void required(std::string_view key, T& out, const Check& check = {}) {
    read_value(required_value(key), out, check);
  }
  // Reads the value of `key` into `out` if present (else `out` keeps its default); returns
  // whether it was present.
  template <class T, class Check = NoCheck>
  bool optional(std::string_view key, T& out, const Check& check = {}) {
    std::optional<ValueReader> value = optional_value(key);
    if (value) {
      read_value(*value, out, check);
    }
    return value.has_value();
  }
  template <class T, class Check = NoCheck>
  bool optional(std::string_view key, std::optional<T>& out, const Check& check = {}) {
    std::optional<ValueReader> value = optional_value(key);
    if (value) {
      T decoded{};
      read_value(*value, decoded, check);
      out = std::move(decoded);
    }
    return value.has_value();
  }
  template <class E>
  bool optional_enum(std::string_view key, E& out,
                     std::initializer_list<std::pair<std::string_view, E>> names) {
    std::optional<ValueReader> value = optional_value(key);
    if (value) {
      out = value->as_enum(names);
    }
    return value.has_value();
  }

  ValueReader required_value(std::string_view key);
  std::optional<ValueReader> optional_value(std::string_view key);
  MapReader required_map(std::string_view key);
  // An empty map if `key` is absent, so defaults apply and finish() still works.
  MapReader optional_map(std::string_view key);
  std::vector<ValueReader> required_sequence(std::string_view key, std::size_t min_size = 0,
                                             std::size_t max_size = SIZE_MAX);
  // No elements if `key` is absent.
  std::vector<ValueReader> optional_sequence(std::string_view key, std::size_t max_size = SIZE_MAX);

  // Throws ConfigError about the map itself.
  [[noreturn]] void fail(const std::string& message) const;
  // Throws ConfigError about the value of `key` (pointing at the map if it is absent).
  [[noreturn]] void fail_at(std::string_view key, const std::string& message) const;

  // Throws ConfigError on the first key no read asked for.
  void finish() const;

 private:
  struct Entry {
    std::string key;
    YAML::Node key_node;
    YAML::Node value;
  };

  const Entry* find(std::string_view key) const;
  void declare(std::string_view key);
  ValueReader value_of(const Entry& entry) const;

  const Source* source_;
  YAML::Node node_;
  std::string path_;
  YAML::Mark mark_;
  std::vector<Entry> entries_;
  std::vector<std::string> known_keys_;
};

// The top-level map of a document.
MapReader root_map(const Document& document);

}  // namespace react::config::detail
