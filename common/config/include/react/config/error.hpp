#pragma once

#include <stdexcept>
#include <string>

namespace react::config {

// The one exception every loader of react_config throws. It names the file, the key path inside
// it and what was wrong; what() is the complete line to show a user (docs/configuration.md):
//
//   FILE: KEY.PATH: MESSAGE (line L, column C)       a value, a key or the file's structure
//   FILE: MESSAGE (line L, column C)                 the same, about the whole document
//   FILE: line L, column C: invalid YAML: DETAIL     the text is not YAML
//   FILE: cannot open file                           the file cannot be read
//
// The parenthesis is left out when the position is not known. Lines and columns count from 1.
class ConfigError : public std::runtime_error {
 public:
  enum class Kind {
    kInvalidValue,  // the YAML is well-formed but does not match the schema
    kInvalidYaml,   // YAML syntax error
    kCannotOpen,    // the file does not exist or cannot be read
  };

  // An error about the value at `key_path` (empty for the whole document). `line` and
  // `column` are 1-based; 0 means unknown.
  ConfigError(std::string file, std::string key_path, std::string message, int line = 0,
              int column = 0);

  // "FILE: line L, column C: invalid YAML: DETAIL".
  static ConfigError invalid_yaml(std::string file, int line, int column, std::string detail);
  // "FILE: cannot open file" (with ": DETAIL" appended if `detail` is not empty).
  static ConfigError cannot_open(std::string file, std::string detail = {});

  Kind kind() const { return kind_; }
  // The file as it was named to the loader (or the source name given to parse_*).
  const std::string& file() const { return file_; }
  // Dotted path with sequence indices, e.g. "robots[3].can.interface"; empty if about the file.
  const std::string& key_path() const { return key_path_; }
  // What was wrong, e.g. "expected string, got map".
  const std::string& message() const { return message_; }
  // 1-based position of the offending text; 0 if unknown.
  int line() const { return line_; }
  int column() const { return column_; }

 private:
  ConfigError(Kind kind, std::string file, std::string key_path, std::string message, int line,
              int column);

  Kind kind_;
  std::string file_;
  std::string key_path_;
  std::string message_;
  int line_;
  int column_;
};

}  // namespace react::config
