#pragma once

#include <array>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>

#include "react/can/error.hpp"
#include "react/can/frame.hpp"
#include "react/core/time.hpp"

// Frame logs in candump's log file format (`candump -l`, `candump -L`), which canplayer,
// log2asc and log2long read back:
//
//   (1699999999.123456) can0 123#DEADBEEF
//
// seconds zero-padded to 10 digits and microseconds to 6, the interface, then the frame in
// cansend notation: 3 hex digits for standard identifiers, 8 for extended ones, upper-case data
// bytes without separators, "R" plus the DLC (if not 0) for remote frames. Error frames print
// their identifier with CAN_ERR_FLAG (0x20000000) set, 8 digits, and their 8 data bytes.
namespace react::can {

// One log line, without the newline.
std::string format_candump(TimeNs stamp, std::string_view interface, const CanFrame& frame);
// The same for a SocketCAN error frame (error classes without the flag, 8 data bytes).
std::string format_candump_error(TimeNs stamp, std::string_view interface,
                                 std::uint32_t error_classes,
                                 const std::array<std::uint8_t, 8>& data);

// One parsed line of a data or remote frame.
struct CandumpRecord {
  TimeNs stamp = 0;  // microsecond resolution
  std::string interface;
  CanFrame frame;

  bool operator==(const CandumpRecord&) const = default;
};

// Parses a line written by candump (or format_candump) holding a data or remote frame; error
// frame lines, CAN FD lines ("##") and anything malformed give an error naming what is wrong.
Result<CandumpRecord> parse_candump(std::string_view line);

// Appends lines to a file, one write per line (so the file is complete up to the last frame if
// the process dies). Thread-safe: a bus logs from send() and receive(), which may run on two
// threads.
class CandumpLogger {
 public:
  // Opens (creates or truncates) `path`.
  static Result<std::unique_ptr<CandumpLogger>> open(const std::string& path);
  ~CandumpLogger();
  CandumpLogger(const CandumpLogger&) = delete;
  CandumpLogger& operator=(const CandumpLogger&) = delete;

  void log(TimeNs stamp, std::string_view interface, const CanFrame& frame);
  void log_error(TimeNs stamp, std::string_view interface, std::uint32_t error_classes,
                 const std::array<std::uint8_t, 8>& data);

 private:
  explicit CandumpLogger(std::FILE* file) : file_(file) {}
  void write_line(const std::string& line);

  std::mutex mutex_;
  std::FILE* file_;
};

}  // namespace react::can
