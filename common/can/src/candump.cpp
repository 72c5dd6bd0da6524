#include "react/can/candump.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cstring>
#include <system_error>

#include "posix.hpp"
#include "react/log/logging.hpp"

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
  return open(path, CandumpLoggerOptions{});
}

Result<std::unique_ptr<CandumpLogger>> CandumpLogger::open(const std::string& path,
                                                           const CandumpLoggerOptions& options) {
  // "e": O_CLOEXEC, so a process the agent starts does not inherit (and keep open) the log.
  std::FILE* file = std::fopen(path.c_str(), "we");
  if (file == nullptr) {
    return Error{ErrorCode::kIo,
                 "candump log '" + path + "': cannot open for writing: " + std::strerror(errno)};
  }
  try {
    return std::unique_ptr<CandumpLogger>(new CandumpLogger(file, path, options));
  } catch (const std::system_error& error) {  // the writer thread could not be started
    std::fclose(file);
    return Error{ErrorCode::kIo,
                 "candump log '" + path + "': cannot start its writer: " + error.what()};
  }
}

CandumpLogger::CandumpLogger(std::FILE* file, std::string path, const CandumpLoggerOptions& options)
    : file_(file),
      path_(std::move(path)),
      flush_interval_(std::max(options.flush_interval, std::chrono::milliseconds(1))),
      ring_(std::max<std::size_t>(options.queue_capacity, 1)),
      writer_([this] { run(); }) {}

CandumpLogger::~CandumpLogger() {
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
  }
  wake_writer_.notify_one();
  writer_.join();  // writes what is queued first
  std::fclose(file_);
}

template <typename Fill>
void CandumpLogger::push(Fill&& fill) {
  bool notify = false;
  {
    std::lock_guard lock(mutex_);
    if (size_ == ring_.size()) {
      ++dropped_;
      return;
    }
    fill(ring_[(head_ + size_) % ring_.size()]);
    ++size_;
    ++queued_;
    // The writer waits for the first record, then collects for a flush interval or until the
    // queue is half full: only those two moments need a notification, so a busy bus does not
    // pay a wake-up per frame.
    notify = size_ == 1 || size_ == half_full();
  }
  if (notify) wake_writer_.notify_one();
}

void CandumpLogger::log(TimeNs stamp, std::string_view interface, const CanFrame& frame) {
  push([&](Record& record) {
    record.stamp = stamp;
    record.error = false;
    record.frame = frame;
    record.interface.assign(interface);  // reuses the slot's capacity
  });
}

void CandumpLogger::log_error(TimeNs stamp, std::string_view interface, std::uint32_t error_classes,
                              const std::array<std::uint8_t, 8>& data) {
  push([&](Record& record) {
    record.stamp = stamp;
    record.error = true;
    record.error_frame.classes = error_classes;
    record.error_frame.data = data;
    record.interface.assign(interface);
  });
}

bool CandumpLogger::flush(std::chrono::nanoseconds timeout) {
  std::unique_lock lock(mutex_);
  const std::uint64_t target = queued_;
  auto done = [&] { return flushed_ >= target; };
  if (done()) return true;
  flush_wanted_ = std::max(flush_wanted_, target);
  wake_writer_.notify_one();
  // wait_for adds the timeout to now(): very long timeouts mean "until done".
  if (timeout >= std::chrono::hours(24 * 365)) {
    flushed_cv_.wait(lock, done);
    return true;
  }
  return flushed_cv_.wait_for(lock, timeout, done);
}

std::uint64_t CandumpLogger::dropped() const {
  std::lock_guard lock(mutex_);
  return dropped_;
}

std::uint64_t CandumpLogger::queued() const {
  std::lock_guard lock(mutex_);
  return queued_;
}

void CandumpLogger::run() {
  // Records are swapped between the queue and this batch, so their interface strings keep
  // their capacity and a steady state allocates nothing.
  std::vector<Record> batch(ring_.size());
  std::uint64_t reported_drops = 0;
  log::RateLimiter warn_limit(10 * kNanosecondsPerSecond);
  std::unique_lock lock(mutex_);
  while (true) {
    // Idle until there is something to do.
    wake_writer_.wait(lock, [&] { return size_ > 0 || stop_ || flush_wanted_ > flushed_; });
    // Then collect for up to a flush interval (one write and flush per interval, not per
    // frame), unless the queue is half full, a flush() waits or the logger closes.
    wake_writer_.wait_for(lock, flush_interval_, [&] {
      return stop_ || flush_wanted_ > flushed_ || size_ >= half_full();
    });
    const std::size_t count = size_;
    for (std::size_t i = 0; i < count; ++i) {
      std::swap(batch[i], ring_[(head_ + i) % ring_.size()]);
    }
    head_ = (head_ + count) % ring_.size();
    size_ = 0;
    const std::uint64_t target = queued_;
    const std::uint64_t drops = dropped_;
    const bool stopping = stop_;
    lock.unlock();

    // File I/O only here, with the lock released: log() never waits for it.
    for (std::size_t i = 0; i < count; ++i) {
      const Record& record = batch[i];
      const std::string line =
          record.error ? format_candump_error(record.stamp, record.interface,
                                              record.error_frame.classes, record.error_frame.data)
                       : format_candump(record.stamp, record.interface, record.frame);
      std::fputs(line.c_str(), file_);
      std::fputc('\n', file_);
    }
    const bool failed = std::fflush(file_) != 0 || std::ferror(file_) != 0;
    const int error = errno;
    if (failed) std::clearerr(file_);
    if (failed || drops != reported_drops) {
      if (auto suppressed = warn_limit.allow(detail::system_now_ns())) {
        if (failed) {
          spdlog::warn("candump log '{}': write failed: {}{}", path_, std::strerror(error),
                       detail::suppressed_note(*suppressed));
        } else {
          spdlog::warn("candump log '{}': the file did not keep up, {} lines dropped so far{}",
                       path_, drops, detail::suppressed_note(*suppressed));
        }
        reported_drops = drops;
      }
    }

    lock.lock();
    flushed_ = target;
    flushed_cv_.notify_all();
    if (stopping && size_ == 0) return;
  }
}

}  // namespace react::can
