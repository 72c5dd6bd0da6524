// deploy/docker: both compose files are valid (Debian's docker-compose, `config`: no engine
// needed) and run what tools/launch/run_simulation.sh runs as plain processes (and, with
// --netns, in network namespaces: the topology of the bridge network): the same services, each
// with the same executable and flags, one DDS domain, a health check; the host variant shares
// IPC and uses shared memory, the bridge variant UDP only with the CAN buses on its broadcast.

#include <gtest/gtest.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "child_process.hpp"
#include "react/config/system.hpp"

namespace react::test {
namespace {

const std::filesystem::path kSource = REACT_SOURCE_DIR;
const std::filesystem::path kBin = std::filesystem::path(REACT_BINARY_DIR) / "bin";
const std::filesystem::path kDocker = kSource / "deploy/docker";

std::vector<std::string> split(const std::string& line) {
  std::istringstream words(line);
  std::vector<std::string> out;
  for (std::string w; words >> w;) out.push_back(w);
  return out;
}

// The flags of a command line in order, each with its value ("" for a switch).
std::vector<std::pair<std::string, std::string>> flags(const std::vector<std::string>& argv) {
  std::vector<std::pair<std::string, std::string>> out;
  for (std::size_t i = 1; i < argv.size(); ++i) {
    if (argv[i].rfind("--", 0) != 0) continue;
    const bool has_value = i + 1 < argv.size() && argv[i + 1].rfind("--", 0) != 0;
    out.emplace_back(argv[i], has_value ? argv[i + 1] : "");
  }
  return out;
}

// run_simulation.sh's processes for transition: host name -> argv.
std::map<std::string, std::vector<std::string>> launcher_commands() {
  const CommandOutput printed =
      run_command({"/bin/bash", (kSource / "tools/launch/run_simulation.sh").string(),
                   (kSource / "config/scenarios/transition.yaml").string(), "--bin", kBin.string(),
                   "--print-commands"});
  EXPECT_EQ(printed.code, 0) << printed.err;
  std::map<std::string, std::vector<std::string>> commands;
  std::istringstream lines(printed.out);
  for (std::string line; std::getline(lines, line);) {
    std::vector<std::string> words = split(line);
    if (words.size() < 2) continue;
    const std::string host = words.front() == "sim" ? "sim_bridge" : words.front();
    words.erase(words.begin());
    commands[host] = words;
  }
  return commands;
}

class ComposeFile : public ::testing::TestWithParam<const char*> {};

TEST_P(ComposeFile, IsValidAndRunsWhatTheLauncherRuns) {
  const bool host = std::string(GetParam()) == "docker-compose.yml";
  const CommandOutput config = run_command(
      {"/usr/bin/env", "docker-compose", "-f", (kDocker / GetParam()).string(), "config"});
  ASSERT_EQ(config.code, 0) << config.err;
  EXPECT_EQ(config.err, "") << "docker-compose config has something to say";
  const YAML::Node compose = YAML::Load(config.out);
  const YAML::Node services = compose["services"];
  ASSERT_TRUE(services && services.IsMap()) << config.out;

  const auto launcher = launcher_commands();
  ASSERT_EQ(launcher.size(), 9u) << "the sim_bridge, the manager and transition's 7 agents";
  ASSERT_EQ(services.size(), launcher.size());
  std::string domain;
  std::string config_file;
  for (const auto& [name, plain] : launcher) {
    SCOPED_TRACE(name);
    const YAML::Node service = services[name];
    ASSERT_TRUE(service) << GetParam() << " has no service " << name;
    const std::vector<std::string> command = service["command"].as<std::vector<std::string>>();
    ASSERT_FALSE(command.empty());
    EXPECT_EQ(command.front(), std::filesystem::path(plain.front()).filename().string());
    const auto want = flags(plain);
    const auto got = flags(command);
    ASSERT_EQ(got.size(), want.size()) << "flags differ from run_simulation.sh's";
    for (std::size_t i = 0; i < want.size(); ++i) {
      EXPECT_EQ(got[i].first, want[i].first);
      const std::string& flag = want[i].first;
      if (flag == "--robot-id" || flag == "--log-level" || flag == "--max-duration") {
        EXPECT_EQ(got[i].second, want[i].second) << flag;
      }
      if (flag == "--scenario") {
        EXPECT_EQ(std::filesystem::path(got[i].second).filename(),
                  std::filesystem::path(want[i].second).filename());
      }
      if (flag == "--config") {
        if (config_file.empty()) config_file = got[i].second;
        EXPECT_EQ(got[i].second, config_file) << "one react.yaml for every service";
      }
    }
    const YAML::Node environment = service["environment"];
    ASSERT_TRUE(environment["REACT_DOMAIN_ID"]) << "no REACT_DOMAIN_ID";
    if (domain.empty()) domain = environment["REACT_DOMAIN_ID"].as<std::string>();
    EXPECT_EQ(environment["REACT_DOMAIN_ID"].as<std::string>(), domain) << "one DDS domain";
    EXPECT_EQ(environment["REACT_CONFIG"].as<std::string>(), config_file);
    const YAML::Node health = service["healthcheck"]["test"];
    ASSERT_TRUE(health && health.size() > 3) << "no health check";
    EXPECT_EQ(health[3].as<std::string>(), "react_inspect");
    if (host) {
      EXPECT_EQ(service["network_mode"].as<std::string>(""), "host");
      EXPECT_EQ(service["ipc"].as<std::string>(""), "host");
    } else {
      EXPECT_TRUE(service["networks"]["react"]) << "not on the react network";
      EXPECT_FALSE(service["ipc"]);
    }
  }

  // The react.yaml the services use, where the image has it: the installed /etc/react (config/)
  // with deploy/docker/config/ as /etc/react/docker.
  const std::string prefix = "/etc/react/docker/";
  ASSERT_EQ(config_file.rfind(prefix, 0), 0u) << config_file;
  const std::filesystem::path etc =
      std::filesystem::temp_directory_path() / ("react-etc-" + std::to_string(getpid()));
  std::filesystem::remove_all(etc);
  std::filesystem::copy(kSource / "config", etc, std::filesystem::copy_options::recursive);
  std::filesystem::copy(kDocker / "config", etc / "docker",
                        std::filesystem::copy_options::recursive);
  const config::SystemConfig system =
      config::load_system(etc / "docker" / config_file.substr(prefix.size()));
  ASSERT_TRUE(system.dds.profiles_file);
  EXPECT_EQ(system.dds.profiles_file->filename(), host ? "shared_memory.xml" : "udp_only.xml");
  EXPECT_EQ(system.fleet.robots.size(), 7u);
  for (const config::RobotConfig& robot : system.fleet.robots) {
    if (host) {
      EXPECT_FALSE(robot.can.udp_address) << "robot " << robot.id << ": the host's loopback";
    } else {
      // The broadcast of the network's subnet (172.28.0.0/16).
      const std::string subnet =
          compose["networks"]["react"]["ipam"]["config"][0]["subnet"].as<std::string>();
      ASSERT_EQ(subnet, "172.28.0.0/16");
      EXPECT_EQ(robot.can.udp_address.value_or(""), "172.28.255.255") << "robot " << robot.id;
    }
  }
  std::filesystem::remove_all(etc);
}

INSTANTIATE_TEST_SUITE_P(Both, ComposeFile,
                         ::testing::Values("docker-compose.yml", "docker-compose.bridge.yml"),
                         [](const ::testing::TestParamInfo<const char*>& param) {
                           return std::string(param.param) == "docker-compose.yml"
                                      ? "HostNetwork"
                                      : "BridgeNetwork";
                         });

}  // namespace
}  // namespace react::test
