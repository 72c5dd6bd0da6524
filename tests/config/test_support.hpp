#pragma once

#include <filesystem>
#include <string>

#include "react/config/error.hpp"

namespace react::config::testing {

// The what() of the ConfigError `load` throws, or a marker if it throws none.
template <class Load>
std::string error_text(Load&& load) {
  try {
    load();
  } catch (const ConfigError& error) {
    return error.what();
  }
  return "(no ConfigError thrown)";
}

inline std::filesystem::path source_dir() { return REACT_SOURCE_DIR; }
inline std::filesystem::path config_dir() { return source_dir() / "config"; }
inline std::filesystem::path data_dir() { return source_dir() / "tests" / "config" / "data"; }
// As a string, for expected messages.
inline std::string data_file(const std::string& name) { return (data_dir() / name).string(); }

}  // namespace react::config::testing
