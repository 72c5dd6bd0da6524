#pragma once

#include <CLI/CLI.hpp>
#include <chrono>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

#include "react/config/system.hpp"
#include "react/core/time.hpp"
#include "react/dds/participant.hpp"

// The edge every process main() shares (DESIGN: "Every executable: --help, --version, --config
// FILE, --log-level"). A main() parses its flags with CLI11, calls start_process(), builds one
// object and waits on a ShutdownSignal.
namespace react::app {

struct CommonOptions {
  // react.yaml (fleet, vehicle, planner, DDS). Default: $REACT_CONFIG if set, else
  // config/react.yaml in the working directory.
  std::filesystem::path config_file;
  std::string log_level = "info";  // one of log::kLevelNames
};

// The default of CommonOptions::config_file (see there).
std::filesystem::path default_config_file();

// Adds --config FILE, --log-level LEVEL and --version to `app` (CLI11 has --help).
void add_common_options(CLI::App& app, CommonOptions& options);

// Fast DDS's own log lines (its default consumer writes warnings to stdout) to stderr, where the
// processes' logs go (log::configure): stdout carries results only.
void dds_log_to_stderr();

// Configures logging for `process` (stderr, dds_log_to_stderr) and loads the configuration. On
// failure prints
// "<process>: <what and where>" to stderr and returns nothing (main() then exits with 2).
std::optional<config::SystemConfig> start_process(std::string_view process,
                                                  const CommonOptions& options);

// The stamps' clock (DESIGN "Time and frames": system time) in ns.
TimeNs system_now();

// The participant react.yaml's dds: section describes, named `name` (e.g. "react_agent/3").
// With dds.security, its identity is DIR/security_identity(name) (deploy/security).
dds::ParticipantOptions participant_options(const config::SystemConfig& system, std::string name);

// The DDS Security identity of a participant: its name without "react_" and "/"
// ("react_agent/3": "agent3", "react_manager": "manager").
std::string security_identity(std::string_view participant_name);

// The files of `identity` in the directory deploy/security/make_security.sh wrote: DIR/ca.pem
// (both CAs), DIR/governance.p7s, DIR/IDENTITY/{cert.pem, key.pem, permissions.p7s}.
dds::SecurityFiles security_files(const std::filesystem::path& dir, const std::string& identity);

// SIGINT and SIGTERM as a shutdown request, without a signal handler or global state: the
// constructor blocks both signals in the calling thread, so create it in main() before any
// thread starts (threads inherit the mask, Fast DDS's too) and the signals stay pending until
// wait() takes them. One per process.
class ShutdownSignal {
 public:
  ShutdownSignal();
  ~ShutdownSignal();
  ShutdownSignal(const ShutdownSignal&) = delete;
  ShutdownSignal& operator=(const ShutdownSignal&) = delete;

  // Waits up to `timeout` for SIGINT or SIGTERM; true if one arrived (now or earlier).
  bool wait(std::chrono::milliseconds timeout);
  bool requested() const { return signal_ != 0; }
  int signal() const { return signal_; }  // the signal received, 0 if none

 private:
  int signal_ = 0;
};

}  // namespace react::app
