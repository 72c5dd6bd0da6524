#include "react/config/error.hpp"

#include <gtest/gtest.h>

namespace react::config {
namespace {

TEST(ConfigError, WhatNamesFileKeyPathMessageAndPosition) {
  const ConfigError error("config/fleet.yaml", "robots[3].can.interface",
                          "expected string, got map", 12, 18);
  EXPECT_STREQ(error.what(),
               "config/fleet.yaml: robots[3].can.interface: expected string, got map "
               "(line 12, column 18)");
  EXPECT_EQ(error.kind(), ConfigError::Kind::kInvalidValue);
  EXPECT_EQ(error.file(), "config/fleet.yaml");
  EXPECT_EQ(error.key_path(), "robots[3].can.interface");
  EXPECT_EQ(error.message(), "expected string, got map");
  EXPECT_EQ(error.line(), 12);
  EXPECT_EQ(error.column(), 18);
}

TEST(ConfigError, OmitsThePositionWhenUnknown) {
  const ConfigError error("config/planner.yaml", "weights.inter", "must be >= 0, got -1");
  EXPECT_STREQ(error.what(), "config/planner.yaml: weights.inter: must be >= 0, got -1");
  EXPECT_EQ(error.line(), 0);
  EXPECT_EQ(error.column(), 0);
}

TEST(ConfigError, OmitsAnEmptyKeyPath) {
  const ConfigError error("a.yaml", "", "expected map, got sequence", 1, 1);
  EXPECT_STREQ(error.what(), "a.yaml: expected map, got sequence (line 1, column 1)");
}

TEST(ConfigError, IsARuntimeError) {
  try {
    throw ConfigError("a.yaml", "x", "missing required key");
  } catch (const std::runtime_error& error) {
    EXPECT_STREQ(error.what(), "a.yaml: x: missing required key");
  }
}

TEST(ConfigError, InvalidYamlPutsThePositionFirst) {
  const ConfigError error = ConfigError::invalid_yaml("a.yaml", 3, 7, "illegal map value");
  EXPECT_STREQ(error.what(), "a.yaml: line 3, column 7: invalid YAML: illegal map value");
  EXPECT_EQ(error.kind(), ConfigError::Kind::kInvalidYaml);
  EXPECT_EQ(error.key_path(), "");
  EXPECT_EQ(error.message(), "invalid YAML: illegal map value");
  EXPECT_EQ(error.line(), 3);
  EXPECT_EQ(error.column(), 7);
}

TEST(ConfigError, CannotOpen) {
  EXPECT_STREQ(ConfigError::cannot_open("missing.yaml").what(), "missing.yaml: cannot open file");
  EXPECT_STREQ(ConfigError::cannot_open("dir", "is a directory").what(),
               "dir: cannot open file: is a directory");
  EXPECT_EQ(ConfigError::cannot_open("x").kind(), ConfigError::Kind::kCannotOpen);
}

TEST(ConfigError, IgnoresANegativePosition) {
  const ConfigError error("a.yaml", "k", "m", -1, -1);
  EXPECT_STREQ(error.what(), "a.yaml: k: m");
  EXPECT_EQ(error.line(), 0);
}

}  // namespace
}  // namespace react::config
