#include "react/log/logging.hpp"

#include <spdlog/spdlog.h>

namespace react::log {

bool configure(std::string_view level_name, std::string_view process_name) {
  const spdlog::level::level_enum level = spdlog::level::from_str(std::string(level_name));
  // from_str maps unknown names to `off`; only accept `off` when asked for by name.
  if (level == spdlog::level::off && level_name != "off") return false;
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
