#include "system_run.hpp"

#include <unistd.h>

#include <chrono>
#include <csignal>
#include <fstream>
#include <iterator>
#include <limits>
#include <regex>
#include <sstream>

#include "child_process.hpp"
#include "react/config/scenario.hpp"

namespace react::test {
namespace {

const std::filesystem::path kSource = REACT_SOURCE_DIR;
const std::filesystem::path kBinary = REACT_BINARY_DIR;

void write(const std::filesystem::path& file, const std::string& text) {
  std::ofstream out(file);
  out << text;
}

// The paper's seven robots, each on a user-space bus named for this test process.
std::string fleet_yaml(const std::string& stem, const std::string& udp_address) {
  std::ostringstream y;
  // The drives' heartbeat and stall timeouts of a loaded shared host (the defaults, 60 and
  // 100 ms, are a robot's with its own cores; other processes here can hold a loop off the CPU
  // that long). The stop times they buy are tested in simulated time (tests/canopen).
  y << "name: system-test\ndrives: {heartbeat_timeout_ms: 300, command_timeout_ms: 400}\n"
    << "robots:\n";
  for (int id = 1; id <= 7; ++id) {
    y << "  - {id: " << id << ", can: {bus: udp, interface: " << stem << "-can" << id
      << (udp_address.empty() ? std::string() : ", udp_address: " + udp_address)
      << ", traction_node: 1, steering_node: 2}}\n";
  }
  return y.str();
}

// The repository's planner.yaml with the solver's time cap at 45 ms of the 50 ms cycle: on a
// loaded machine the default 20 ms cap would end solves by the clock rather than by their
// iterations, and the run would depend on the machine's speed; this way the iterations end them.
std::string planner_yaml() {
  std::ifstream in(kSource / "config/planner.yaml");
  std::stringstream text;
  text << in.rdbuf();
  return std::regex_replace(text.str(), std::regex("time_cap_ms: *[0-9.]+"), "time_cap_ms: 45");
}

std::string tail_of(const std::filesystem::path& file, std::size_t lines) {
  std::ifstream in(file);
  std::vector<std::string> all;
  for (std::string line; std::getline(in, line);) all.push_back(line);
  std::string out;
  for (std::size_t i = all.size() > lines ? all.size() - lines : 0; i < all.size(); ++i) {
    out += "  " + all[i] + "\n";
  }
  return out;
}

}  // namespace

std::filesystem::path write_test_config(const std::filesystem::path& dir, const std::string& stem,
                                        const std::filesystem::path& dds_profile,
                                        const std::string& can_udp_address,
                                        const std::filesystem::path& security_dir) {
  write(dir / "fleet.yaml", fleet_yaml(stem, can_udp_address));
  const std::filesystem::path profile =
      dds_profile.empty() ? kSource / "config/dds/udp_only.xml" : dds_profile;
  write(dir / "planner.yaml", planner_yaml());
  const std::filesystem::path config_file = dir / "react.yaml";
  write(config_file,
        "fleet_file: fleet.yaml\nvehicle_file: " + (kSource / "config/vehicle.yaml").string() +
            "\nplanner_file: planner.yaml\ndds:\n  profiles_file: " + profile.string() + "\n" +
            (security_dir.empty() ? "" : "  security: " + security_dir.string() + "\n"));
  return config_file;
}

SystemRun::SystemRun(const SystemRunOptions& options) {
  const std::string stem = "systest-" + std::to_string(getpid());
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / (stem + "-" + options.scenario.stem().string());
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  config_file_ = write_test_config(dir, stem, options.dds_profile, options.can_udp_address,
                                   options.security_dir);

  out_ = dir / "out";
  const std::filesystem::path launcher =
      options.launcher.empty() ? kSource / "tools/launch/run_simulation.sh" : options.launcher;
  std::vector<std::string> argv = {
      "/bin/bash",           launcher.string(), options.scenario.string(),  "--out",
      out_.string(),         "--bin",           (kBinary / "bin").string(), "--config",
      config_file_.string(), "--json"};
  argv.insert(argv.end(), options.extra_args.begin(), options.extra_args.end());
  launcher_ = std::make_unique<ChildProcess>(
      argv, std::vector<std::string>{"REACT_DOMAIN_ID=" + std::to_string(domain_id())});
}

SystemRun::~SystemRun() {
  if (!finished_) stop();
}

int SystemRun::domain_id() const { return test_domain_id(); }

SystemRunResult SystemRun::wait(std::chrono::seconds limit) {
  const std::optional<int> code = launcher_->wait(limit);
  if (!code) terminate();
  return finish(code);  // no code: it did not end in time
}

bool SystemRun::wait_until_started(std::chrono::seconds limit) {
  const auto deadline = std::chrono::steady_clock::now() + limit;
  while (std::chrono::steady_clock::now() < deadline) {
    std::ifstream log(out_ / "logs" / "sim_bridge.log");
    for (std::string line; std::getline(log, line);) {
      if (line.find("] run started: ") != std::string::npos) return true;
    }
    if (launcher_->wait(std::chrono::milliseconds(100))) return false;
  }
  return false;
}

SystemRunResult SystemRun::stop() { return finish(terminate()); }

std::optional<int> SystemRun::terminate() {
  launcher_->signal(SIGTERM);  // the launcher stops its processes
  const std::optional<int> code = launcher_->wait(std::chrono::seconds(20));
  if (!code) {
    launcher_->signal(SIGKILL);
    launcher_->wait(std::chrono::seconds(10));
    processes_using(config_file_, SIGKILL);
  }
  return code;
}

SystemRunResult SystemRun::finish(std::optional<int> exit_code) {
  finished_ = true;
  SystemRunResult result;
  result.out = out_;
  if (exit_code) result.exit_code = *exit_code;
  std::ifstream metrics(result.out / "metrics.json");
  if (metrics) {
    try {
      result.metrics = nlohmann::json::parse(metrics);
    } catch (const nlohmann::json::exception&) {
    }
  }
  if (std::filesystem::exists(result.out / "logs")) {
    for (const auto& log : std::filesystem::directory_iterator(result.out / "logs")) {
      result.logs_tail += log.path().filename().string() + ":\n" + tail_of(log.path(), 5);
    }
  }
  return result;
}

SystemRunResult run_system(const SystemRunOptions& options) {
  const config::ScenarioConfig scenario = config::load_scenario(options.scenario);
  return SystemRun(options).wait(std::chrono::seconds(static_cast<int>(scenario.duration_s) + 120));
}

int processes_using(const std::filesystem::path& file, int signal) {
  int count = 0;
  for (const auto& entry : std::filesystem::directory_iterator("/proc")) {
    const std::string name = entry.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::ifstream in(entry.path() / "cmdline");
    const std::string cmdline((std::istreambuf_iterator<char>(in)),
                              std::istreambuf_iterator<char>());
    if (cmdline.find(file.string()) == std::string::npos) continue;
    ++count;
    if (signal != 0) kill(std::stoi(name), signal);
  }
  return count;
}

double metric(const nlohmann::json& metrics, const std::string& key) {
  const nlohmann::json& v = metrics.at(key);
  if (v.is_null()) return std::numeric_limits<double>::infinity();
  if (v.is_boolean()) return v.get<bool>() ? 1.0 : 0.0;
  return v.get<double>();
}

}  // namespace react::test
