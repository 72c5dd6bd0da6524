#include "react/can/candump.hpp"

#include <cerrno>
#include <charconv>
#include <cstring>

namespace react::can {
namespace {

constexpr char kHex[] = "0123456789ABCDEF";
constexpr std::uint32_t kErrFlag = 0x20000000U;  // CAN_ERR_FLAG

std::string stamp_prefix(TimeNs stamp, std::string_view interface) {
  if (stamp < 0) stamp = 0;
  const auto seconds = static_cast<unsigned long long>(stamp / kNanosecondsPerSecond);
  const auto micros = static_cast<unsigned long long>((stamp % kNanosecondsPerSecond) / 1000);
  char buffer[64];
  const int length = std::snprintf(buffer, sizeof buffer, "(%010llu.%06llu) ", seconds, micros);
  std::string line(buffer, static_cast<std::size_t>(length));
  line += interface;
  line += ' ';
  return line;
}

Error bad_line(std::string_view line, const std::string& why) {
  return Error{ErrorCode::kInvalidArgument, "candump line '" + std::string(line) + "': " + why};
}

int hex_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  return -1;
}

bool parse_hex(std::string_view text, std::uint32_t& value) {
  if (text.empty()) return false;
  value = 0;
  for (char c : text) {
    const int digit = hex_value(c);
    if (digit < 0) return false;
    value = (value << 4) | static_cast<std::uint32_t>(digit);
  }
  return true;
}

bool parse_decimal(std::string_view text, unsigned long long& value) {
  if (text.empty()) return false;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  return error == std::errc() && end == text.data() + text.size();
}

}  // namespace

std::string format_candump(TimeNs stamp, std::string_view interface, const CanFrame& frame) {
  return stamp_prefix(stamp, interface) + to_string(frame);
}

std::string format_candump_error(TimeNs stamp, std::string_view interface,
                                 std::uint32_t error_classes,
                                 const std::array<std::uint8_t, 8>& data) {
  char id[16];
  std::snprintf(id, sizeof id, "%08X#", (error_classes & kMaxExtendedId) | kErrFlag);
  std::string line = stamp_prefix(stamp, interface) + id;
  for (std::uint8_t byte : data) {
    line += kHex[byte >> 4];
    line += kHex[byte & 0xF];
  }
  return line;
}

Result<CandumpRecord> parse_candump(std::string_view line) {
  while (!line.empty() && (line.back() == '\n' || line.back() == '\r')) line.remove_suffix(1);
  // "(seconds.micros) interface frame"
  if (line.size() < 2 || line.front() != '(') return bad_line(line, "does not start with '('");
  const auto close = line.find(')');
  const auto dot = line.find('.');
  if (close == std::string_view::npos || dot == std::string_view::npos || dot > close) {
    return bad_line(line, "no (seconds.microseconds) timestamp");
  }
  unsigned long long seconds = 0;
  unsigned long long micros = 0;
  const std::string_view micros_text = line.substr(dot + 1, close - dot - 1);
  if (!parse_decimal(line.substr(1, dot - 1), seconds) || micros_text.size() != 6 ||
      !parse_decimal(micros_text, micros) ||
      seconds > static_cast<unsigned long long>(INT64_MAX / kNanosecondsPerSecond) - 1) {
    return bad_line(line, "malformed timestamp");
  }
  if (close + 1 >= line.size() || line[close + 1] != ' ') {
    return bad_line(line, "no space after the timestamp");
  }
  const std::string_view rest = line.substr(close + 2);
  const auto space = rest.find(' ');
  if (space == 0 || space == std::string_view::npos) return bad_line(line, "no interface");
  CandumpRecord record;
  record.stamp =
      static_cast<TimeNs>(seconds) * kNanosecondsPerSecond + static_cast<TimeNs>(micros) * 1000;
  record.interface = std::string(rest.substr(0, space));
  std::string_view text = rest.substr(space + 1);
  // candump appends " T"/" R" (direction) in newer versions; those are not frames' business.
  if (const auto extra = text.find(' '); extra != std::string_view::npos) {
    text = text.substr(0, extra);
  }

  const auto hash = text.find('#');
  if (hash == std::string_view::npos) return bad_line(line, "no '#' in the frame");
  const std::string_view id_text = text.substr(0, hash);
  std::string_view body = text.substr(hash + 1);
  if (!body.empty() && body.front() == '#')
    return bad_line(line, "CAN FD frames are not supported");
  std::uint32_t id = 0;
  if ((id_text.size() != 3 && id_text.size() != 8) || !parse_hex(id_text, id)) {
    return bad_line(line, "identifier must be 3 or 8 hex digits");
  }
  CanFrame& frame = record.frame;
  frame.format = id_text.size() == 8 ? IdFormat::kExtended : IdFormat::kStandard;
  if (frame.extended() && (id & kErrFlag) != 0) {
    return bad_line(line, "an error frame, not a data frame");
  }
  frame.id = id;
  if (!body.empty() && body.front() == 'R') {
    frame.remote = true;
    if (body.size() > 2) return bad_line(line, "remote frame: at most one DLC digit after R");
    if (body.size() == 2) {
      const int dlc = hex_value(body[1]);
      if (dlc < 0 || dlc > kMaxDlc) return bad_line(line, "remote frame: DLC must be 0..8");
      frame.dlc = static_cast<std::uint8_t>(dlc);
    }
  } else {
    if (body.size() % 2 != 0) return bad_line(line, "odd number of data hex digits");
    if (body.size() > 2 * kMaxDlc) return bad_line(line, "more than 8 data bytes");
    for (std::size_t i = 0; i < body.size(); i += 2) {
      const int high = hex_value(body[i]);
      const int low = hex_value(body[i + 1]);
      if (high < 0 || low < 0) return bad_line(line, "data is not hex");
      frame.data[i / 2] = static_cast<std::uint8_t>(high << 4 | low);
    }
    frame.dlc = static_cast<std::uint8_t>(body.size() / 2);
  }
  if (auto valid = validate(frame); !valid) return bad_line(line, valid.error().message);
  return record;
}

Result<std::unique_ptr<CandumpLogger>> CandumpLogger::open(const std::string& path) {
  std::FILE* file = std::fopen(path.c_str(), "w");
  if (file == nullptr) {
    return Error{ErrorCode::kIo,
                 "candump log '" + path + "': cannot open for writing: " + std::strerror(errno)};
  }
  return std::unique_ptr<CandumpLogger>(new CandumpLogger(file));
}

CandumpLogger::~CandumpLogger() { std::fclose(file_); }

void CandumpLogger::log(TimeNs stamp, std::string_view interface, const CanFrame& frame) {
  write_line(format_candump(stamp, interface, frame));
}

void CandumpLogger::log_error(TimeNs stamp, std::string_view interface, std::uint32_t error_classes,
                              const std::array<std::uint8_t, 8>& data) {
  write_line(format_candump_error(stamp, interface, error_classes, data));
}

void CandumpLogger::write_line(const std::string& line) {
  std::lock_guard lock(mutex_);
  std::fputs(line.c_str(), file_);
  std::fputc('\n', file_);
  // Flushed per line: frames come at most a few thousand a second, and a log that stops short
  // of the crash it should explain is worse than the syscalls.
  std::fflush(file_);
}

}  // namespace react::can
