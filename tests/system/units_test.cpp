// deploy/systemd as systemd reads it: `systemd-analyze verify` finds nothing to say about the
// units (with their executables taken from this build), the flags on each ExecStart are flags
// its process has, and every variable they use is set in react.env.

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "child_process.hpp"

namespace react::test {
namespace {

const std::filesystem::path kBin = std::filesystem::path(REACT_BINARY_DIR) / "bin";
const std::filesystem::path kUnits = std::filesystem::path(REACT_SOURCE_DIR) / "deploy/systemd";
// The units of REACT's own processes (Type=notify), and all of them.
const char* const kServices[] = {"react-agent@.service", "react-manager.service",
                                 "react-sim-bridge.service"};
const char* const kAllServices[] = {"react-agent@.service", "react-manager.service",
                                    "react-sim-bridge.service", "react-discovery-server.service"};

std::string read(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

struct Output {
  int code = -1;
  std::string text;  // stdout and stderr
};

// argv[0] found on PATH.
Output run(std::vector<std::string> argv) {
  argv.insert(argv.begin(), "/usr/bin/env");
  const CommandOutput out = run_command(argv);
  return {out.code, out.out + out.err};
}

// The value of `key` in the unit's text (its last assignment), "" if none.
std::string unit_value(const std::string& unit, const std::string& key) {
  std::string value;
  std::istringstream lines(unit);
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind(key + "=", 0) == 0) value = line.substr(key.size() + 1);
  }
  return value;
}

TEST(Units, SystemdAnalyzeVerifyFindsNothing) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("react-units-" + std::to_string(getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  std::vector<std::string> argv = {"systemd-analyze", "verify", "--man=no"};
  for (const auto& entry : std::filesystem::directory_iterator(kUnits)) {
    const std::string name = entry.path().filename().string();
    if (entry.path().extension() != ".service" && entry.path().extension() != ".target") continue;
    std::ofstream(dir / name) << std::regex_replace(
        read(entry.path()), std::regex("/usr/bin/react_"), kBin.string() + "/react_");
    // A template is verified as an instance (robot 1).
    const std::string instance = std::regex_replace(name, std::regex("@\\."), "@1.");
    argv.push_back((dir / instance).string());
  }
  ASSERT_EQ(argv.size(), 8u) << "four services and the target, found " << argv.size() - 3;
  const Output out = run(argv);
  EXPECT_EQ(out.code, 0) << out.text;
  EXPECT_EQ(out.text, "") << "systemd-analyze verify has something to say";
  std::filesystem::remove_all(dir);
}

TEST(Units, ExecStartUsesVariablesOfReactEnvAndFlagsTheProcessHas) {
  std::set<std::string> env_names;
  std::istringstream env(read(kUnits / "react.env"));
  for (std::string line; std::getline(env, line);) {
    if (line.empty() || line[0] == '#') continue;
    const auto eq = line.find('=');
    ASSERT_NE(eq, std::string::npos) << "react.env: not NAME=value: " << line;
    env_names.insert(line.substr(0, eq));
  }
  for (const char* service : kAllServices) {
    const std::string exec = unit_value(read(kUnits / service), "ExecStart");
    const std::regex variable("\\$\\{([A-Z_]+)\\}");
    for (auto it = std::sregex_iterator(exec.begin(), exec.end(), variable);
         it != std::sregex_iterator(); ++it) {
      EXPECT_TRUE(env_names.count((*it)[1].str()) == 1)
          << service << ": " << (*it)[1] << " is not set in react.env";
    }
  }
  for (const char* service : kServices) {
    const std::string unit = read(kUnits / service);
    const std::string exec = unit_value(unit, "ExecStart");
    ASSERT_FALSE(exec.empty()) << service;
    EXPECT_EQ(unit_value(unit, "Type"), "notify") << service;
    EXPECT_NE(unit_value(unit, "WatchdogSec"), "") << service;
    EXPECT_EQ(unit_value(unit, "EnvironmentFile"), "/etc/react/react.env") << service;
    std::smatch program;
    ASSERT_TRUE(std::regex_search(exec, program, std::regex("^/usr/bin/(\\S+)"))) << exec;
    const Output help = run({(kBin / program[1].str()).string(), "--help"});
    ASSERT_EQ(help.code, 0) << help.text;
    const std::regex flag("(--[a-z][a-z-]*)");
    for (auto it = std::sregex_iterator(exec.begin(), exec.end(), flag);
         it != std::sregex_iterator(); ++it) {
      const std::regex whole("(^|[\\s,])" + (*it)[1].str() + "([\\s,=]|$)");
      EXPECT_TRUE(std::regex_search(help.text, whole))
          << service << ": " << program[1] << " has no " << (*it)[1];
    }
  }
}

// 60-react-dds.conf names kernel settings this kernel has, and lets a socket have the buffers the
// Fast DDS profiles ask for (the kernel cuts a larger request to rmem_max silently).
TEST(Units, SysctlAllowsTheBuffersTheDdsProfilesAskFor) {
  std::map<std::string, long> settings;
  std::istringstream lines(read(kUnits / "60-react-dds.conf"));
  for (std::string line; std::getline(lines, line);) {
    std::smatch m;
    if (line.empty() || line[0] == '#') continue;
    ASSERT_TRUE(std::regex_match(line, m, std::regex("([a-z_.]+) = ([0-9]+)"))) << line;
    std::string path = m[1].str();
    std::replace(path.begin(), path.end(), '.', '/');
    EXPECT_TRUE(std::filesystem::exists("/proc/sys/" + path)) << m[1] << " is not a setting";
    settings[m[1].str()] = std::stol(m[2].str());
  }
  ASSERT_EQ(settings.count("net.core.rmem_max"), 1u);
  long asked = 0;
  const std::regex buffer("<(receiveBufferSize|listenSocketBufferSize)>([0-9]+)<");
  for (const auto& entry : std::filesystem::directory_iterator(
           std::filesystem::path(REACT_SOURCE_DIR) / "config/dds")) {
    const std::string xml = read(entry.path());
    for (auto it = std::sregex_iterator(xml.begin(), xml.end(), buffer);
         it != std::sregex_iterator(); ++it) {
      asked = std::max(asked, std::stol((*it)[2].str()));
    }
  }
  EXPECT_GT(asked, 0) << "no buffer size in config/dds";
  EXPECT_GE(settings["net.core.rmem_max"], asked);
}

// The Debian package (cpack -G DEB, deploy/CMakeLists.txt): the four executables, which run
// from it, the configuration as conffiles, the units, the sysctl file and the postinst.
TEST(Package, DebHasTheServicesTheirConfigurationAndUnits) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("react-deb-" + std::to_string(getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const Output pack = run({"cpack", "--config",
                           (std::filesystem::path(REACT_BINARY_DIR) / "CPackConfig.cmake").string(),
                           "-G", "DEB", "-B", dir.string()});
  ASSERT_EQ(pack.code, 0) << pack.text;
  std::filesystem::path deb;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().extension() == ".deb") deb = entry.path();
  }
  ASSERT_FALSE(deb.empty()) << pack.text;

  const Output info = run({"dpkg-deb", "--info", deb.string()});
  ASSERT_EQ(info.code, 0) << info.text;
  for (const char* part : {"Package: react-fleet", "postinst", "conffiles", "libfastrtps2.9"}) {
    EXPECT_NE(info.text.find(part), std::string::npos) << part << " missing in\n" << info.text;
  }
  const std::filesystem::path root = dir / "root";
  ASSERT_EQ(run({"dpkg-deb", "-x", deb.string(), root.string()}).code, 0);
  for (const char* file :
       {"usr/bin/react_agent", "usr/bin/react_manager", "usr/bin/react_sim_bridge",
        "usr/bin/react_inspect", "etc/react/react.yaml", "etc/react/react.env",
        "etc/react/dds/udp_only.xml", "etc/react/scenarios/transition.yaml",
        "usr/lib/systemd/system/react-agent@.service",
        "usr/lib/systemd/system/react-discovery-server.service",
        "usr/lib/systemd/system/react.target", "usr/lib/sysctl.d/60-react-dds.conf",
        "usr/share/doc/react-fleet/README.md"}) {
    EXPECT_TRUE(std::filesystem::exists(root / file)) << file << " is not in the package";
  }
  for (const char* program : {"react_agent", "react_manager", "react_sim_bridge"}) {
    const Output version = run({(root / "usr/bin" / program).string(), "--version"});
    EXPECT_EQ(version.code, 0) << program << ": " << version.text;
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace react::test
