#include "react/log/logging.hpp"

#include <glog/logging.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <memory>
#include <mutex>
#include <string>

namespace react::log {
namespace {

// glog's severity as a spdlog level, one below: a solver's warning (Ceres' line search) is a
// debug line to whoever runs the robots, its errors a warning.
spdlog::level::level_enum level_of(google::LogSeverity severity) {
  switch (severity) {
    case google::GLOG_INFO:
      return spdlog::level::trace;
    case google::GLOG_WARNING:
      return spdlog::level::debug;
    case google::GLOG_ERROR:
      return spdlog::level::warn;
    default:
      return spdlog::level::critical;
  }
}

// Ceres logs through glog: its lines go to the default spdlog logger, not to stderr or files.
class GlogToSpdlog final : public google::LogSink {
 public:
  using google::LogSink::send;
  void send(google::LogSeverity severity, const char* /*full_filename*/, const char* base_filename,
            int line, const google::LogMessageTime& /*time*/, const char* message,
            std::size_t message_len) override {
    spdlog::log(level_of(severity), "{}:{}: {}", base_filename, line,
                std::string_view(message, message_len));
  }
};

void route_glog(std::string_view process_name) {
  static GlogToSpdlog sink;
  static std::once_flag once;
  static std::string name;
  std::call_once(once, [process_name] {
    name = process_name.empty() ? std::string("react") : std::string(process_name);
    if (!google::IsGoogleLoggingInitialized()) google::InitGoogleLogging(name.c_str());
    for (int severity = google::GLOG_INFO; severity < google::NUM_SEVERITIES; ++severity) {
      google::SetLogDestination(severity, "");  // no log files
    }
    FLAGS_logtostderr = false;
    FLAGS_stderrthreshold = google::NUM_SEVERITIES;  // nothing straight to stderr
    google::AddLogSink(&sink);
  });
}

}  // namespace

bool configure(std::string_view level_name, std::string_view process_name) {
  const spdlog::level::level_enum level = spdlog::level::from_str(std::string(level_name));
  // from_str maps unknown names to `off`; only accept `off` when asked for by name.
  if (level == spdlog::level::off && level_name != "off") return false;
  // Logs go to stderr: stdout is for a process's results (metrics, samples) and pipes.
  auto sink = std::make_shared<spdlog::sinks::stderr_color_sink_mt>();
  spdlog::set_default_logger(std::make_shared<spdlog::logger>(
      process_name.empty() ? std::string("react") : std::string(process_name), sink));
  spdlog::set_level(level);
  std::string pattern = "[%Y-%m-%d %H:%M:%S.%e] [%^%l%$] ";
  if (!process_name.empty()) {
    pattern.append("[").append(process_name).append("] ");
  }
  pattern.append("%v");
  spdlog::set_pattern(pattern);
  route_glog(process_name);
  return true;
}

std::optional<std::uint64_t> RateLimiter::allow(TimeNs now) {
  if (last_ && now - *last_ < interval_) {
    ++suppressed_;
    return std::nullopt;
  }
  last_ = now;
  const std::uint64_t suppressed = suppressed_;
  suppressed_ = 0;
  return suppressed;
}

}  // namespace react::log
