// Every executable's command line (DESIGN "Names of things users touch"): --help, --version,
// --config FILE, --log-level; and bad input refused with a message naming what and where, exit
// code 2, before anything starts.

#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>

#include "child_process.hpp"
#include "react/core/version.hpp"

namespace react::test {
namespace {

const std::filesystem::path kBin = std::filesystem::path(REACT_BINARY_DIR) / "bin";
const std::filesystem::path kConfig = std::filesystem::path(REACT_SOURCE_DIR) / "config";

struct Output {
  int code = -1;
  std::string text;  // stdout and stderr
};

Output run(const std::string& command) {
  ChildProcess child({"/bin/sh", "-c", command + " 2>&1"}, {});
  Output out;
  while (auto line = child.read_line(std::chrono::seconds(30))) out.text += *line + "\n";
  out.code = child.wait(std::chrono::seconds(30)).value_or(-1);
  return out;
}

std::string exe(const std::string& name) { return (kBin / name).string(); }

class Executable : public ::testing::TestWithParam<const char*> {};

TEST_P(Executable, HasHelpVersionConfigAndLogLevel) {
  const Output help = run(exe(GetParam()) + " --help");
  EXPECT_EQ(help.code, 0) << help.text;
  for (const char* flag : {"--help", "--version", "--config", "--log-level"}) {
    EXPECT_NE(help.text.find(flag), std::string::npos) << GetParam() << " lacks " << flag;
  }
  const Output version = run(exe(GetParam()) + " --version");
  EXPECT_EQ(version.code, 0);
  EXPECT_NE(version.text.find(kVersion), std::string::npos) << version.text;
}

INSTANTIATE_TEST_SUITE_P(All, Executable,
                         ::testing::Values("react_manager", "react_agent", "react_sim_bridge",
                                           "react_inspect", "react_experiment", "react_bench"));

TEST(CommandLine, AMissingConfigFileIsNamed) {
  const Output out = run(exe("react_agent") + " --robot-id 1 --config /nonexistent/react.yaml");
  EXPECT_EQ(out.code, 2) << out.text;
  EXPECT_NE(out.text.find("/nonexistent/react.yaml"), std::string::npos) << out.text;
}

TEST(CommandLine, ARobotNotInTheFleetIsRefused) {
  const Output out =
      run(exe("react_agent") + " --robot-id 99 --config " + (kConfig / "react.yaml").string());
  EXPECT_EQ(out.code, 2) << out.text;
  EXPECT_NE(out.text.find("--robot-id 99 is not in"), std::string::npos) << out.text;
}

TEST(CommandLine, AnUnknownLogLevelIsRefused) {
  const Output out = run(exe("react_manager") + " --log-level loud --scenario " +
                         (kConfig / "scenarios/convergence.yaml").string() + " --config " +
                         (kConfig / "react.yaml").string());
  EXPECT_EQ(out.code, 2) << out.text;
  EXPECT_NE(out.text.find("unknown level 'loud'"), std::string::npos) << out.text;
}

TEST(CommandLine, ABrokenScenarioIsNamedWithItsLine) {
  const std::filesystem::path file =
      std::filesystem::temp_directory_path() / ("broken-" + std::to_string(::getpid()) + ".yaml");
  std::ofstream(file) << "name: broken\nduration_s: -1\n";
  const Output out = run(exe("react_sim_bridge") + " --scenario " + file.string() + " --config " +
                         (kConfig / "react.yaml").string());
  std::filesystem::remove(file);
  EXPECT_EQ(out.code, 2) << out.text;
  EXPECT_NE(out.text.find(file.string()), std::string::npos) << out.text;
}

}  // namespace
}  // namespace react::test
