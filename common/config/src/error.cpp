#include "react/config/error.hpp"

#include <utility>

namespace react::config {
namespace {

int normalized_line(int line) { return line > 0 ? line : 0; }
int normalized_column(int line, int column) { return line > 0 && column > 0 ? column : 0; }

std::string position_suffix(int line, int column) {
  if (line == 0) {
    return {};
  }
  return " (line " + std::to_string(line) + ", column " + std::to_string(column) + ")";
}

std::string format_what(ConfigError::Kind kind, const std::string& file,
                        const std::string& key_path, const std::string& message, int line,
                        int column) {
  switch (kind) {
    case ConfigError::Kind::kInvalidYaml:
      if (line != 0) {
        return file + ": line " + std::to_string(line) + ", column " + std::to_string(column) +
               ": " + message;
      }
      return file + ": " + message;
    case ConfigError::Kind::kCannotOpen:
      return file + ": " + message;
    case ConfigError::Kind::kInvalidValue:
      break;
  }
  std::string what = file + ": ";
  if (!key_path.empty()) {
    what += key_path + ": ";
  }
  return what + message + position_suffix(line, column);
}

}  // namespace

ConfigError::ConfigError(std::string file, std::string key_path, std::string message, int line,
                         int column)
    : ConfigError(Kind::kInvalidValue, std::move(file), std::move(key_path), std::move(message),
                  line, column) {}

ConfigError::ConfigError(Kind kind, std::string file, std::string key_path, std::string message,
                         int line, int column)
    : std::runtime_error(format_what(kind, file, key_path, message, normalized_line(line),
                                     normalized_column(line, column))),
      kind_(kind),
      file_(std::move(file)),
      key_path_(std::move(key_path)),
      message_(std::move(message)),
      line_(normalized_line(line)),
      column_(normalized_column(line, column)) {}

ConfigError ConfigError::invalid_yaml(std::string file, int line, int column, std::string detail) {
  return ConfigError(Kind::kInvalidYaml, std::move(file), {}, "invalid YAML: " + detail, line,
                     column);
}

ConfigError ConfigError::cannot_open(std::string file, std::string detail) {
  std::string message = "cannot open file";
  if (!detail.empty()) {
    message += ": " + detail;
  }
  return ConfigError(Kind::kCannotOpen, std::move(file), {}, std::move(message), 0, 0);
}

}  // namespace react::config
