#pragma once

// Small POSIX helpers shared by the two bus implementations (internal).

#include <poll.h>
#include <sys/eventfd.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdint>
#include <cstring>
#include <optional>
#include <string>
#include <utility>

#include "react/can/bus.hpp"
#include "react/can/candump.hpp"
#include "react/core/time.hpp"

namespace react::can::detail {

// Owns a file descriptor; closes it when destroyed or replaced.
class UniqueFd {
 public:
  UniqueFd() = default;
  explicit UniqueFd(int fd) : fd_(fd) {}
  ~UniqueFd() { reset(); }
  UniqueFd(UniqueFd&& other) noexcept : fd_(std::exchange(other.fd_, -1)) {}
  UniqueFd& operator=(UniqueFd&& other) noexcept {
    if (this != &other) {
      reset();
      fd_ = std::exchange(other.fd_, -1);
    }
    return *this;
  }
  UniqueFd(const UniqueFd&) = delete;
  UniqueFd& operator=(const UniqueFd&) = delete;

  int get() const { return fd_; }
  bool valid() const { return fd_ >= 0; }
  void reset() {
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
  }

 private:
  int fd_ = -1;
};

// System clock in ns: the clock of every stamp in the project (DESIGN.md "Time and frames").
inline TimeNs system_now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

// " (N similar messages suppressed)" for a rate-limited log line, or "" if none were.
inline std::string suppressed_note(std::uint64_t suppressed) {
  return suppressed == 0 ? std::string()
                         : " (" + std::to_string(suppressed) + " similar messages suppressed)";
}

inline std::string errno_text(int error) { return std::strerror(error); }

inline Error io_error(const std::string& what, int error) {
  return Error{ErrorCode::kIo, what + ": " + errno_text(error)};
}

// setsockopt for a plain value; returns errno or 0.
template <typename T>
int set_option(int fd, int level, int name, const T& value) {
  return ::setsockopt(fd, level, name, &value, sizeof value) == 0 ? 0 : errno;
}

using SteadyClock = std::chrono::steady_clock;

// now + timeout, saturating: a timeout too long to add (nanoseconds::max(), or anything past
// the clock's range) gives time_point::max(), "no deadline", instead of signed overflow (UB).
// Negative timeouts count as 0.
inline SteadyClock::time_point deadline_after(SteadyClock::time_point now,
                                              std::chrono::nanoseconds timeout) {
  if (timeout <= std::chrono::nanoseconds::zero()) return now;
  const auto room = SteadyClock::time_point::max() - now;
  if (timeout >= room) return SteadyClock::time_point::max();
  return now + std::chrono::duration_cast<SteadyClock::duration>(timeout);
}

// The longest single ppoll(); callers loop until their deadline, so "no deadline" is a loop of
// these rather than a timespec the kernel might reject.
inline constexpr std::chrono::hours kMaxPollWait{24};

// Waits for the requests' events for at most `wait` (clamped to 0..kMaxPollWait); the number of
// ready descriptors (revents filled in), 0 on timeout or EINTR (the caller's loop looks at the
// clock again).
inline int poll_fds(pollfd* requests, nfds_t count, std::chrono::nanoseconds wait) {
  wait = std::clamp<std::chrono::nanoseconds>(wait, std::chrono::nanoseconds::zero(), kMaxPollWait);
  const auto seconds = std::chrono::duration_cast<std::chrono::seconds>(wait);
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(seconds.count());
  ts.tv_nsec = static_cast<long>((wait - seconds).count());
  for (nfds_t i = 0; i < count; ++i) requests[i].revents = 0;
  const int ready = ::ppoll(requests, count, &ts, nullptr);
  return ready > 0 ? ready : 0;
}

// Waits for `events` on `fd` for at most `wait`; the revents, 0 on timeout or EINTR.
inline short poll_one(int fd, short events, std::chrono::nanoseconds wait) {
  pollfd request{};
  request.fd = fd;
  request.events = events;
  return poll_fds(&request, 1, wait) > 0 ? request.revents : 0;
}

// wake() for a receive() blocked in ppoll: an eventfd that is part of its poll set. wake()
// makes it readable (from any thread, never blocks); take() consumes it. Sticky until taken,
// so a wake() just before the wait still ends it.
class Waker {
 public:
  // The eventfd, or an error naming `where`.
  static Result<Waker> create(const std::string& where) {
    Waker waker;
    waker.fd_ = UniqueFd(::eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC));
    if (!waker.fd_.valid()) return io_error(where + ": eventfd", errno);
    return waker;
  }
  int fd() const { return fd_.get(); }
  void wake() const {
    const std::uint64_t one = 1;
    // EAGAIN only if the counter is at its maximum: it is readable then anyway.
    [[maybe_unused]] const ssize_t written = ::write(fd_.get(), &one, sizeof one);
  }
  // True if wake() was called since the last take() (and resets it).
  bool take() const {
    std::uint64_t count = 0;
    return ::read(fd_.get(), &count, sizeof count) == static_cast<ssize_t>(sizeof count);
  }

 private:
  UniqueFd fd_;
};

// What recvmsg's control messages said (SO_TIMESTAMPNS, SO_RXQ_OVFL).
struct ControlInfo {
  std::optional<TimeNs> stamp;
  std::optional<std::uint32_t> drop_count;
};

// Receives one datagram/frame into `buffer` without blocking; the size, or -1 with errno set.
// MSG_TRUNC in `truncated` when it was larger than the buffer.
ssize_t receive_one(int fd, void* buffer, std::size_t size, ControlInfo& info, bool& truncated);

// Checks an interface or bus name: 1..max_length characters, none of them whitespace or a
// control character; SocketCAN names additionally no '/' or ':' and not "." or "..".
Result<bool> validate_interface_name(BusKind kind, const std::string& name);

// Opens the two implementations (bus.cpp picks one). `logger` may be null.
Result<std::unique_ptr<CanBus>> open_socketcan(const BusOptions& options,
                                               std::unique_ptr<CandumpLogger> logger);
Result<std::unique_ptr<CanBus>> open_udp(const BusOptions& options,
                                         std::unique_ptr<CandumpLogger> logger);

}  // namespace react::can::detail
