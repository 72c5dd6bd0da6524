#include "reader.hpp"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <system_error>

namespace react::config::detail {
namespace {

constexpr std::size_t kMaxQuotedLength = 40;

int line_of(const YAML::Mark& mark) { return mark.is_null() ? 0 : mark.line + 1; }
int column_of(const YAML::Mark& mark) { return mark.is_null() ? 0 : mark.column + 1; }

[[noreturn]] void throw_at(const Source& source, const std::string& path,
                           const std::string& message, const YAML::Mark& mark) {
  throw ConfigError(source.name, path, message, line_of(mark), column_of(mark));
}

// Quoted scalars ('5', "5") and !!str are strings, never numbers or booleans.
bool is_explicit_string(const YAML::Node& node) {
  return node.Tag() == "!" || node.Tag() == "tag:yaml.org,2002:str";
}

std::string quote(std::string_view text) {
  std::string shown;
  for (const char c : text) {
    if (shown.size() >= kMaxQuotedLength) {
      shown += "...";
      break;
    }
    if (c == '\n') {
      shown += "\\n";
    } else if (c == '\t') {
      shown += "\\t";
    } else {
      shown += c;
    }
  }
  return "'" + shown + "'";
}

std::string lowercase(std::string_view text) {
  std::string lower(text);
  std::transform(lower.begin(), lower.end(), lower.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return lower;
}

// YAML's spellings of infinity and not-a-number, and the C ones from_chars would accept.
bool names_non_finite(std::string_view text) {
  std::string lower = lowercase(text);
  if (!lower.empty() && (lower.front() == '+' || lower.front() == '-')) {
    lower.erase(0, 1);
  }
  return lower == ".inf" || lower == ".nan" || lower == "inf" || lower == "nan" ||
         lower == "infinity";
}

// "+5" reads as "5"; "+-5" stays invalid.
std::string_view strip_plus(std::string_view text) {
  if (text.size() > 1 && text[0] == '+' && text[1] != '-' && text[1] != '+') {
    text.remove_prefix(1);
  }
  return text;
}

// Parses the whole of `text` as a double; leading '+' allowed.
std::optional<double> parse_double(std::string_view text, bool* out_of_range) {
  *out_of_range = false;
  text = strip_plus(text);
  if (text.empty()) {
    return std::nullopt;
  }
  double value = 0.0;
  const auto result = std::from_chars(text.data(), text.data() + text.size(), value);
  if (result.ptr != text.data() + text.size()) {
    return std::nullopt;
  }
  if (result.ec == std::errc::result_out_of_range) {
    // Overflow is an error; underflow (1e-400) reads as the nearest double, as strtod does.
    const double nearest = std::strtod(std::string(text).c_str(), nullptr);
    if (!std::isfinite(nearest) || std::fabs(nearest) == HUGE_VAL) {
      *out_of_range = true;
      return std::nullopt;
    }
    return nearest;
  }
  if (result.ec != std::errc()) {
    return std::nullopt;
  }
  return value;
}

}  // namespace

std::string describe(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Map:
      return "map";
    case YAML::NodeType::Sequence:
      return "sequence";
    case YAML::NodeType::Null:
      return "null";
    case YAML::NodeType::Scalar:
      return quote(node.Scalar());
    case YAML::NodeType::Undefined:
      break;
  }
  return "nothing";
}

std::filesystem::path resolve_path(const std::filesystem::path& base_dir,
                                   const std::filesystem::path& path) {
  if (path.is_absolute()) {
    return path.lexically_normal();
  }
  return (base_dir / path).lexically_normal();
}

std::string alternatives(const std::vector<std::string_view>& names) {
  std::string text;
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (i > 0) {
      text += i + 1 == names.size() ? " or " : ", ";
    }
    text += names[i];
  }
  return text;
}

Document parse_document(std::string_view yaml, std::string_view source_name) {
  Document document{Source{std::string(source_name), {}}, {}};
  std::vector<YAML::Node> documents;
  try {
    documents = YAML::LoadAll(std::string(yaml));
  } catch (const YAML::Exception& error) {
    throw ConfigError::invalid_yaml(document.source.name, line_of(error.mark),
                                    column_of(error.mark), error.msg);
  }
  if (documents.empty()) {
    throw ConfigError(document.source.name, {}, "expected map, got empty file");
  }
  if (documents.size() > 1) {
    const YAML::Mark mark = documents[1].Mark();
    throw ConfigError(document.source.name, {},
                      "expected one YAML document, got " + std::to_string(documents.size()),
                      line_of(mark), column_of(mark));
  }
  document.root = documents.front();
  return document;
}

Document read_document(const std::filesystem::path& file) {
  const std::string name = file.string();
  std::error_code error;
  if (std::filesystem::is_directory(file, error)) {
    throw ConfigError::cannot_open(name, "is a directory");
  }
  std::ifstream stream(file, std::ios::binary);
  if (!stream) {
    const int open_errno = errno;
    if (!std::filesystem::exists(file, error) || open_errno == 0 || open_errno == ENOENT) {
      throw ConfigError::cannot_open(name);
    }
    throw ConfigError::cannot_open(name, std::strerror(open_errno));
  }
  std::ostringstream text;
  text << stream.rdbuf();
  if (stream.bad()) {
    throw ConfigError::cannot_open(name, "read error");
  }
  Document document = parse_document(text.str(), name);
  document.source.base_dir = file.parent_path();
  return document;
}

MapReader root_map(const Document& document) {
  return ValueReader(document.source, document.root, {}, document.root.Mark()).as_map();
}

// ---------------------------------------------------------------------------------------------
// ValueReader

ValueReader::ValueReader(const Source& source, YAML::Node node, std::string path, YAML::Mark mark)
    : source_(&source), node_(std::move(node)), path_(std::move(path)), mark_(mark) {}

void ValueReader::fail(const std::string& message) const {
  throw_at(*source_, path_, message, mark_);
}

std::string ValueReader::as_string() const {
  if (!node_.IsScalar()) {
    fail("expected string, got " + describe(node_));
  }
  return node_.Scalar();
}

std::string ValueReader::scalar_for_number(std::string_view expected) const {
  if (!node_.IsScalar()) {
    fail("expected " + std::string(expected) + ", got " + describe(node_));
  }
  if (is_explicit_string(node_)) {
    fail("expected " + std::string(expected) + ", got quoted string " + describe(node_));
  }
  return node_.Scalar();
}

double ValueReader::as_number() const {
  const std::string text = scalar_for_number("number");
  bool out_of_range = false;
  const std::optional<double> value = parse_double(text, &out_of_range);
  if (out_of_range || names_non_finite(text) || (value && !std::isfinite(*value))) {
    fail("expected finite number, got " + describe(node_));
  }
  if (!value) {
    fail("expected number, got " + describe(node_));
  }
  return *value;
}

std::int64_t ValueReader::as_integer() const {
  const std::string scalar = scalar_for_number("integer");
  const std::string_view original = scalar;
  std::string_view text = original;
  text = strip_plus(text);
  std::int64_t value = 0;
  const auto result = std::from_chars(text.data(), text.data() + text.size(), value);
  if (!text.empty() && result.ptr == text.data() + text.size()) {
    if (result.ec == std::errc::result_out_of_range) {
      fail("integer out of range, got " + quote(original));
    }
    if (result.ec == std::errc()) {
      return value;
    }
  }
  fail("expected integer, got " + describe(node_));
}

bool ValueReader::as_bool() const {
  const std::string text = scalar_for_number("true or false");
  if (text == "true" || text == "True" || text == "TRUE") {
    return true;
  }
  if (text == "false" || text == "False" || text == "FALSE") {
    return false;
  }
  fail("expected true or false, got " + describe(node_));
}

Eigen::Vector2d ValueReader::as_vector2(std::string_view shape) const {
  if (!node_.IsSequence()) {
    fail("expected " + std::string(shape) + ", got " + describe(node_));
  }
  if (node_.size() != 2) {
    fail("expected " + std::string(shape) + ", got " + std::to_string(node_.size()) + " elements");
  }
  const std::vector<ValueReader> elements = as_sequence();
  return {elements[0].as_number(), elements[1].as_number()};
}

Pose2 ValueReader::as_pose(std::string_view shape) const {
  if (!node_.IsSequence()) {
    fail("expected " + std::string(shape) + ", got " + describe(node_));
  }
  if (node_.size() != 3) {
    fail("expected " + std::string(shape) + ", got " + std::to_string(node_.size()) + " elements");
  }
  const std::vector<ValueReader> elements = as_sequence();
  Pose2 pose;
  pose.position = {elements[0].as_number(), elements[1].as_number()};
  pose.heading = elements[2].as_number();
  return pose;
}

std::filesystem::path ValueReader::as_path() const {
  const std::string text = as_string();
  if (text.empty()) {
    fail("must not be empty");
  }
  return resolve_path(source_->base_dir, text);
}

MapReader ValueReader::as_map() const {
  if (!node_.IsMap()) {
    fail("expected map, got " + describe(node_));
  }
  return MapReader(*source_, node_, path_, mark_);
}

std::vector<ValueReader> ValueReader::as_sequence(std::size_t min_size,
                                                  std::size_t max_size) const {
  if (!node_.IsSequence()) {
    fail("expected sequence, got " + describe(node_));
  }
  const std::size_t size = node_.size();
  if (size < min_size) {
    fail("must have at least " + std::to_string(min_size) +
         (min_size == 1 ? " element" : " elements") + ", got " + std::to_string(size));
  }
  if (size > max_size) {
    fail("must have at most " + std::to_string(max_size) + " elements, got " +
         std::to_string(size));
  }
  std::vector<ValueReader> elements;
  elements.reserve(size);
  for (std::size_t i = 0; i < size; ++i) {
    YAML::Node element = node_[i];
    const YAML::Mark mark = element.Mark().is_null() ? mark_ : element.Mark();
    elements.emplace_back(*source_, element, path_ + "[" + std::to_string(i) + "]", mark);
  }
  return elements;
}

// ---------------------------------------------------------------------------------------------
// MapReader

MapReader::MapReader(const Source& source, YAML::Node node, std::string path, YAML::Mark mark)
    : source_(&source), node_(std::move(node)), path_(std::move(path)), mark_(mark) {
  for (auto it = node_.begin(); it != node_.end(); ++it) {
    const YAML::Node key_node = it->first;
    if (!key_node.IsScalar()) {
      throw_at(*source_, path_, "expected string key, got " + describe(key_node), key_node.Mark());
    }
    const std::string key = key_node.Scalar();
    if (const Entry* first = find(key)) {
      throw_at(
          *source_, path_of(key),
          "duplicate key (first at line " + std::to_string(line_of(first->key_node.Mark())) + ")",
          key_node.Mark());
    }
    entries_.push_back(Entry{key, key_node, it->second});
  }
}

std::string MapReader::path_of(std::string_view key) const {
  if (path_.empty()) {
    return std::string(key);
  }
  return path_ + "." + std::string(key);
}

const MapReader::Entry* MapReader::find(std::string_view key) const {
  for (const Entry& entry : entries_) {
    if (entry.key == key) {
      return &entry;
    }
  }
  return nullptr;
}

void MapReader::declare(std::string_view key) {
  if (std::find(known_keys_.begin(), known_keys_.end(), key) == known_keys_.end()) {
    known_keys_.emplace_back(key);
  }
}

ValueReader MapReader::value_of(const Entry& entry) const {
  // An empty value (`key:`) has no useful position of its own: point at the key.
  const bool point_at_key = entry.value.IsNull() || entry.value.Mark().is_null();
  return ValueReader(*source_, entry.value, path_of(entry.key),
                     point_at_key ? entry.key_node.Mark() : entry.value.Mark());
}

std::optional<ValueReader> MapReader::optional_value(std::string_view key) {
  declare(key);
  if (const Entry* entry = find(key)) {
    return value_of(*entry);
  }
  return std::nullopt;
}

ValueReader MapReader::required_value(std::string_view key) {
  std::optional<ValueReader> value = optional_value(key);
  if (!value) {
    throw_at(*source_, path_of(key), "missing required key", mark_);
  }
  return *value;
}

MapReader MapReader::required_map(std::string_view key) { return required_value(key).as_map(); }

MapReader MapReader::optional_map(std::string_view key) {
  std::optional<ValueReader> value = optional_value(key);
  if (value) {
    return value->as_map();
  }
  return MapReader(*source_, YAML::Node(YAML::NodeType::Map), path_of(key), mark_);
}

std::vector<ValueReader> MapReader::required_sequence(std::string_view key, std::size_t min_size,
                                                      std::size_t max_size) {
  return required_value(key).as_sequence(min_size, max_size);
}

std::vector<ValueReader> MapReader::optional_sequence(std::string_view key, std::size_t max_size) {
  std::optional<ValueReader> value = optional_value(key);
  if (value) {
    return value->as_sequence(0, max_size);
  }
  return {};
}

void MapReader::fail(const std::string& message) const {
  throw_at(*source_, path_, message, mark_);
}

void MapReader::fail_at(std::string_view key, const std::string& message) const {
  if (const Entry* entry = find(key)) {
    value_of(*entry).fail(message);
  }
  throw_at(*source_, path_of(key), message, mark_);
}

void MapReader::finish() const {
  for (const Entry& entry : entries_) {
    if (std::find(known_keys_.begin(), known_keys_.end(), entry.key) != known_keys_.end()) {
      continue;
    }
    std::string known;
    for (const std::string& key : known_keys_) {
      known += known.empty() ? key : ", " + key;
    }
    throw_at(*source_, path_of(entry.key), "unknown key (expected one of: " + known + ")",
             entry.key_node.Mark());
  }
}

}  // namespace react::config::detail
