// A formation kept in a sample file comes back exactly; files of another type, truncated or
// holding an invalid sample are refused with the reason (react_manager --state).

#include "react/dds/sample_file.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>
#include <limits>
#include <string>

#include "samples.hpp"

namespace react::dds {
namespace {

class SampleFile : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("react_sample_file_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  std::filesystem::path file(const std::string& name) const { return dir_ / name; }
  static std::string read(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  }
  static void write(const std::filesystem::path& path, const std::string& bytes) {
    std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
  }
  static std::string error_of(const std::filesystem::path& path, const RobotRoster& roster) {
    const Result<Formation> loaded = load_sample<FormationTopic>(path, roster);
    return loaded.ok() ? std::string("loaded") : loaded.error().message;
  }

  std::filesystem::path dir_;
};

TEST_F(SampleFile, AFormationComesBackExactlyAndReplacesTheLastOne) {
  const std::filesystem::path path = file("formation.state");
  ASSERT_TRUE(save_sample<FormationTopic>(path, test::make_formation(3)).ok());
  const Formation newer = test::make_formation(4);
  ASSERT_TRUE(save_sample<FormationTopic>(path, newer).ok());
  const Result<Formation> loaded = load_sample<FormationTopic>(path, RobotRoster::any());
  ASSERT_TRUE(loaded.ok()) << loaded.error().message;
  EXPECT_EQ(*loaded, newer);
  EXPECT_EQ(std::filesystem::directory_iterator(dir_)->path(), path);  // no partial file left
  EXPECT_EQ(read(path).rfind("react-sample react::msg::Formation ", 0), 0u);
}

TEST_F(SampleFile, WhatIsNotAValidFormationOfTheFleetIsRefusedWithTheReason) {
  const std::filesystem::path good = file("good.state");
  ASSERT_TRUE(save_sample<FormationTopic>(good, test::make_formation(3)).ok());
  const std::string bytes = read(good);

  EXPECT_NE(error_of(file("missing.state"), RobotRoster::any()).find("cannot open"),
            std::string::npos);
  write(file("empty.state"), "");
  EXPECT_NE(error_of(file("empty.state"), RobotRoster::any()).find("empty"), std::string::npos);
  write(file("text.state"), "slots: 3\n");
  EXPECT_NE(error_of(file("text.state"), RobotRoster::any()).find("not a sample file"),
            std::string::npos);
  std::string other = bytes;
  other.replace(other.find("Formation"), 9, "Trajectory");
  write(file("other.state"), other);
  EXPECT_NE(error_of(file("other.state"), RobotRoster::any()).find("not a react::msg::Formation"),
            std::string::npos);
  write(file("truncated.state"), bytes.substr(0, bytes.size() - 5));
  EXPECT_NE(error_of(file("truncated.state"), RobotRoster::any()).find("truncated"),
            std::string::npos);
  // The right length, the payload bytes all 0xff: undecodable.
  const std::size_t body = bytes.find('\n') + 1;
  std::string garbled = bytes.substr(0, body) + std::string(bytes.size() - body, '\xff');
  write(file("garbled.state"), garbled);
  EXPECT_NE(error_of(file("garbled.state"), RobotRoster::any()), "loaded");
  // A valid formation, of robots another fleet has.
  EXPECT_NE(error_of(good, RobotRoster{10, 11}).find("invalid react::msg::Formation"),
            std::string::npos);

  Formation bad = test::make_formation(5);
  bad.reference_speed = std::numeric_limits<double>::quiet_NaN();
  const Result<bool> refused = save_sample<FormationTopic>(file("bad.state"), bad);
  ASSERT_FALSE(refused.ok());
  EXPECT_NE(refused.error().message.find("invalid"), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(file("bad.state")));
}

}  // namespace
}  // namespace react::dds
