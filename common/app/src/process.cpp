#include "react/app/process.hpp"

#include <signal.h>

#include <cerrno>
#include <cstdlib>
#include <fastdds/dds/log/Log.hpp>
#include <fastdds/dds/log/StdoutErrConsumer.hpp>
#include <iostream>

#include "react/config/error.hpp"
#include "react/core/version.hpp"
#include "react/log/logging.hpp"

namespace react::app {
namespace {

sigset_t shutdown_signals() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  return set;
}

}  // namespace

void dds_log_to_stderr() {
  namespace fdds = eprosima::fastdds::dds;
  auto consumer = std::make_unique<fdds::StdoutErrConsumer>();
  consumer->stderr_threshold(fdds::Log::Kind::Info);
  fdds::Log::ClearConsumers();
  fdds::Log::RegisterConsumer(std::move(consumer));
}

std::filesystem::path default_config_file() {
  if (const char* env = std::getenv("REACT_CONFIG"); env != nullptr && *env != '\0') return env;
  return "config/react.yaml";
}

void add_common_options(CLI::App& app, CommonOptions& options) {
  options.config_file = default_config_file();
  app.set_version_flag("--version", std::string(kVersion));
  app.add_option("--config", options.config_file,
                 "react.yaml: fleet, vehicle, planner and DDS settings (default $REACT_CONFIG, "
                 "else config/react.yaml)")
      ->capture_default_str();
  app.add_option("--log-level", options.log_level, "log level: " + std::string(log::kLevelNames))
      ->capture_default_str();
}

std::optional<config::SystemConfig> start_process(std::string_view process,
                                                  const CommonOptions& options) {
  if (!log::configure(options.log_level, process)) {
    std::cerr << process << ": --log-level: unknown level '" << options.log_level << "' (one of "
              << log::kLevelNames << ")\n";
    return std::nullopt;
  }
  dds_log_to_stderr();
  try {
    return config::load_system(options.config_file);
  } catch (const config::ConfigError& e) {
    std::cerr << process << ": " << e.what() << "\n";
  } catch (const std::exception& e) {
    std::cerr << process << ": " << options.config_file.string() << ": " << e.what() << "\n";
  }
  return std::nullopt;
}

TimeNs system_now() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

dds::ParticipantOptions participant_options(const config::SystemConfig& system, std::string name) {
  dds::ParticipantOptions options;
  options.name = std::move(name);
  options.domain_id = system.dds.domain_id;
  if (system.dds.profiles_file) options.profiles_file = system.dds.profiles_file->string();
  options.profile = system.dds.participant_profile;
  if (system.dds.security) {
    options.security = security_files(*system.dds.security, security_identity(options.name));
  }
  return options;
}

dds::SecurityFiles security_files(const std::filesystem::path& dir, const std::string& identity) {
  dds::SecurityFiles files;
  files.identity_ca = (dir / "ca.pem").string();
  files.permissions_ca = files.identity_ca;
  files.governance = (dir / "governance.p7s").string();
  files.identity_certificate = (dir / identity / "cert.pem").string();
  files.private_key = (dir / identity / "key.pem").string();
  files.permissions = (dir / identity / "permissions.p7s").string();
  return files;
}

std::string security_identity(std::string_view participant_name) {
  std::string identity(participant_name);
  if (identity.rfind("react_", 0) == 0) identity.erase(0, 6);
  std::erase(identity, '/');
  return identity;
}

ShutdownSignal::ShutdownSignal() {
  const sigset_t set = shutdown_signals();
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
}

ShutdownSignal::~ShutdownSignal() = default;  // the signals stay blocked: the process is ending

bool ShutdownSignal::wait(std::chrono::milliseconds timeout) {
  if (signal_ != 0) return true;
  const sigset_t set = shutdown_signals();
  const auto ms = std::max<std::int64_t>(0, timeout.count());
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(ms / 1000);
  ts.tv_nsec = static_cast<long>((ms % 1000) * 1'000'000);
  const int received = sigtimedwait(&set, nullptr, &ts);
  if (received > 0) signal_ = received;
  return signal_ != 0;
}

}  // namespace react::app
