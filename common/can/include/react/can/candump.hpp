#pragma once

#include <array>
#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include "react/can/error.hpp"
#include "react/can/event.hpp"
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

// How a CandumpLogger buffers. Set fields one by one.
struct CandumpLoggerOptions {
  // Lines that may wait for the writer thread. When the queue is full (the file system stalls,
  // the log is a pipe nobody reads) further lines are dropped and counted (dropped()), never
  // waited for: the bus never blocks on its log. Default 8192 lines: about 1 s of a saturated
  // 1 Mbit/s bus, many seconds of a robot's drive traffic (the queue and the writer's batch
  // take some 80 bytes a line each, 1.3 MB in all); at least 1.
  std::size_t queue_capacity = 8192;
  // The writer hands its buffered lines to the kernel (fflush) at least this often while it has
  // any, so a crash loses at most this much of the log; default 100 ms, at least 1 ms.
  std::chrono::milliseconds flush_interval{100};
};

// Appends lines to a file from a writer thread of its own. log() and log_error() only put a
// record in a bounded queue (no formatting, no file I/O, no allocation once the queue's slots
// have held an interface name of that length): a bus calls them from send() and receive(),
// which must not wait for a disk (an SD card's writeback stall can take tens of ms, long
// enough to trip a CiA 402 drive's heartbeat). The writer formats, writes and flushes every
// flush_interval; when the queue is full lines are dropped and counted. The destructor writes
// what is queued, flushes and closes (it waits for the file, so a stuck file stalls it).
// Thread-safe.
class CandumpLogger {
 public:
  // Opens (creates or truncates) `path`, close-on-exec, and starts the writer thread.
  static Result<std::unique_ptr<CandumpLogger>> open(const std::string& path);
  static Result<std::unique_ptr<CandumpLogger>> open(const std::string& path,
                                                     const CandumpLoggerOptions& options);
  ~CandumpLogger();
  CandumpLogger(const CandumpLogger&) = delete;
  CandumpLogger& operator=(const CandumpLogger&) = delete;

  // Queue one line; never blocks on the file.
  void log(TimeNs stamp, std::string_view interface, const CanFrame& frame);
  void log_error(TimeNs stamp, std::string_view interface, std::uint32_t error_classes,
                 const std::array<std::uint8_t, 8>& data);

  // Waits up to `timeout` until every line queued before the call is written and flushed to
  // the kernel; false if the writer did not get there in time (e.g. the file blocks). For tests
  // and orderly shutdown, never for a control loop.
  bool flush(std::chrono::nanoseconds timeout = std::chrono::nanoseconds::max());

  // Lines dropped because the queue was full, since open.
  std::uint64_t dropped() const;
  // Lines queued (not dropped), since open.
  std::uint64_t queued() const;

 private:
  struct Record {
    TimeNs stamp = 0;
    bool error = false;
    CanFrame frame;          // !error
    ErrorFrame error_frame;  // error
    std::string interface;
  };

  CandumpLogger(std::FILE* file, std::string path, const CandumpLoggerOptions& options);
  // Reserves a queue slot and fills it via `fill`; counts a drop if the queue is full.
  template <typename Fill>
  void push(Fill&& fill);
  void run();
  std::size_t half_full() const { return (ring_.size() + 1) / 2; }

  std::FILE* const file_;
  const std::string path_;
  const std::chrono::milliseconds flush_interval_;

  mutable std::mutex mutex_;  // guards the queue and counters below; never held for file I/O
  std::condition_variable wake_writer_;
  std::condition_variable flushed_cv_;
  std::vector<Record> ring_;  // queue_capacity slots
  std::size_t head_ = 0;      // oldest queued record
  std::size_t size_ = 0;
  std::uint64_t queued_ = 0;  // records accepted so far
  std::uint64_t dropped_ = 0;
  std::uint64_t flushed_ = 0;       // records written and flushed (a prefix of the queued)
  std::uint64_t flush_wanted_ = 0;  // a flush() waits until flushed_ reaches this
  bool stop_ = false;
  std::thread writer_;  // last: started once everything above is initialised
};

}  // namespace react::can
