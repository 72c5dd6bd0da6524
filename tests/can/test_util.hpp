#pragma once

// Helpers shared by the CAN tests.

#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "react/can/bus.hpp"

namespace react::can::test {

using namespace std::chrono_literals;

// Bounds how long a failure takes to show on a loaded machine; never a speed requirement.
inline constexpr auto kGenerous = std::chrono::seconds(60);

// Aborts the test binary with a message unless destroyed within `limit`: a call that should
// never block but does becomes a failure instead of a hang. A generous bound, not a speed test.
class Watchdog {
 public:
  explicit Watchdog(std::string what, std::chrono::nanoseconds limit = kGenerous)
      : what_(std::move(what)), thread_([this, limit] {
          std::unique_lock lock(mutex_);
          if (!done_cv_.wait_for(lock, limit, [this] { return done_; })) {
            std::fprintf(stderr, "watchdog: %s did not finish in time: it blocked\n",
                         what_.c_str());
            std::abort();
          }
        }) {}
  ~Watchdog() {
    {
      std::lock_guard lock(mutex_);
      done_ = true;
    }
    done_cv_.notify_one();
    thread_.join();
  }
  Watchdog(const Watchdog&) = delete;
  Watchdog& operator=(const Watchdog&) = delete;

 private:
  const std::string what_;
  std::mutex mutex_;
  std::condition_variable done_cv_;
  bool done_ = false;
  std::thread thread_;  // last: starts once the members above exist
};

// A FIFO that is already full and whose read end nobody reads: a log file whose very first
// write blocks, as on an SD card stuck in writeback. (The FIFO is filled with newlines through
// a write end of its own, so the blocking does not depend on how fast anything runs.) drain()
// then reads everything until the last writer closes (EOF) and returns it; the filler shows
// up as empty lines.
class StuckFifo {
 public:
  explicit StuckFifo(std::string path) : path_(std::move(path)) {
    ::unlink(path_.c_str());
    if (::mkfifo(path_.c_str(), 0600) != 0) return;
    // Non-blocking opens: the read end must exist before any write end can open without
    // blocking.
    fd_ = ::open(path_.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
    filler_ = ::open(path_.c_str(), O_WRONLY | O_NONBLOCK | O_CLOEXEC);
    if (fd_ < 0 || filler_ < 0) return;
    const std::string newlines(4096, '\n');
    while (::write(filler_, newlines.data(), newlines.size()) > 0) {
    }
    ok_ = errno == EAGAIN;  // full
  }
  ~StuckFifo() {
    if (fd_ >= 0) ::close(fd_);
    if (filler_ >= 0) ::close(filler_);
    ::unlink(path_.c_str());
  }
  StuckFifo(const StuckFifo&) = delete;
  StuckFifo& operator=(const StuckFifo&) = delete;

  bool ok() const { return ok_; }
  const std::string& path() const { return path_; }
  // Reads (blocking) until every other writer has closed the FIFO.
  std::string drain() {
    ::close(filler_);
    filler_ = -1;
    ::fcntl(fd_, F_SETFL, ::fcntl(fd_, F_GETFL) & ~O_NONBLOCK);
    std::string data;
    char buffer[4096];
    while (true) {
      const ssize_t got = ::read(fd_, buffer, sizeof buffer);
      if (got > 0) {
        data.append(buffer, static_cast<std::size_t>(got));
      } else if (got == 0 || errno != EINTR) {
        return data;
      }
    }
  }

 private:
  std::string path_;
  int fd_ = -1;
  int filler_ = -1;
  bool ok_ = false;
};

// The non-empty lines of `text` (without their newlines; a last line without one is dropped
// as partial).
inline std::vector<std::string> complete_lines(const std::string& text) {
  std::vector<std::string> lines;
  std::size_t start = 0;
  for (std::size_t end; (end = text.find('\n', start)) != std::string::npos; start = end + 1) {
    if (end > start) lines.push_back(text.substr(start, end - start));
  }
  return lines;
}

// A UDP bus name no other test process uses at the same time.
inline std::string unique_bus_name(const std::string& stem) {
  static std::atomic<int> counter{0};
  return stem + "-" + std::to_string(::getpid()) + "-" + std::to_string(counter++);
}

inline BusOptions udp_options(const std::string& name) {
  BusOptions options;
  options.kind = BusKind::kUdp;
  options.interface = name;
  return options;
}

inline std::unique_ptr<CanBus> open_or_die(const BusOptions& options) {
  auto bus = open_bus(options);
  if (!bus.ok()) throw std::runtime_error(bus.error().message);
  return std::move(bus).value();
}

// The next frame, skipping events (collected into `events` if given); nullopt on timeout.
inline std::optional<CanFrame> next_frame(CanBus& bus, std::chrono::nanoseconds timeout = kGenerous,
                                          std::vector<BusEvent>* events = nullptr) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (true) {
    const auto left = deadline - std::chrono::steady_clock::now();
    if (left <= std::chrono::nanoseconds::zero()) return std::nullopt;
    Received received = bus.receive(left);
    if (const CanFrame* frame = received.frame()) return *frame;
    if (const BusEvent* event = received.event(); event != nullptr && events != nullptr) {
      events->push_back(*event);
    }
  }
}

// The next event, skipping frames; nullopt on timeout.
inline std::optional<BusEvent> next_event(CanBus& bus,
                                          std::chrono::nanoseconds timeout = kGenerous) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (true) {
    const auto left = deadline - std::chrono::steady_clock::now();
    if (left <= std::chrono::nanoseconds::zero()) return std::nullopt;
    Received received = bus.receive(left);
    if (const BusEvent* event = received.event()) return *event;
  }
}

// A marker frame tests send last: once it arrives, everything sent before it by the same sender
// has arrived too (frames from one sender keep their order).
inline CanFrame marker(std::uint8_t n = 0) { return make_frame(0x7FE, {0x4D, n}).value(); }

// receive(nanoseconds::max()) means "no deadline" (now + max would overflow): a frame that `a`
// sends from another thread ends it, and so does b.wake() from another thread. Returns what the
// woken receive() gave.
inline Received receive_without_deadline_ends_by_frame_then_wake(CanBus& a, CanBus& b) {
  std::thread sender([&] {
    std::this_thread::sleep_for(20ms);
    EXPECT_TRUE(a.send(marker()).ok());
  });
  Received received = b.receive(std::chrono::nanoseconds::max());
  sender.join();
  EXPECT_NE(received.frame(), nullptr);
  if (received.frame() != nullptr) {
    EXPECT_EQ(*received.frame(), marker());
  }
  std::thread waker([&] {
    std::this_thread::sleep_for(20ms);
    b.wake();
  });
  received = b.receive(std::chrono::nanoseconds::max());
  waker.join();
  EXPECT_TRUE(received.woken);
  return received;
}

}  // namespace react::can::test
