#include "react/log/logging.hpp"

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <memory>

namespace react::log {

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
