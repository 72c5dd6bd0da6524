// The SocketCAN bus: a raw CAN socket (CAN_RAW) bound to one kernel interface.
//
// Why it is built this way:
// - Non-blocking socket, ppoll() with the caller's timeout: receive() never waits longer than
//   asked, send() never waits at all (a full queue is the caller's to handle). The mutex is
//   only ever held for non-blocking work (a write() to the non-blocking socket, queue and
//   counter updates): the candump log is a queue drained by its own thread, so no file I/O
//   happens under it and send() cannot be held up behind a receive() that logs.
// - wake(): an eventfd polled with the socket, so another thread can end a wait (shutdown).
// - Filters run in the kernel (CAN_RAW_FILTER), so unwanted traffic never wakes the process.
// - Every error class is enabled (CAN_RAW_ERR_FILTER = CAN_ERR_MASK); error frames are decoded
//   into BusEvents and never returned as frames.
// - When the interface goes down the kernel marks the socket (sk_err = ENETDOWN, so poll says
//   POLLERR and send fails); when it is unregistered (ip link del, USB adapter unplugged) the
//   socket is also unbound (ENODEV) and forgets its filters. A socket that only saw a down/up
//   keeps working afterwards, so it is kept (no frame sent right after "up" is missed); one that
//   lost its interface is replaced by a fresh, fully configured socket once the name is back.
//   While down, receive() looks at the interface flags every reconnect_interval.

#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <spdlog/spdlog.h>
#include <sys/ioctl.h>

#include <deque>
#include <mutex>
#include <vector>

#include "posix.hpp"
#include "react/can/bus.hpp"
#include "react/log/logging.hpp"

namespace react::can::detail {
namespace {

// filter.cpp and event.cpp spell these out to stay free of kernel headers; hold them to it.
static_assert(CAN_EFF_FLAG == 0x80000000U && CAN_RTR_FLAG == 0x40000000U &&
              CAN_ERR_FLAG == 0x20000000U && CAN_SFF_MASK == kMaxStandardId &&
              CAN_EFF_MASK == kMaxExtendedId && CAN_RAW_FILTER_MAX == kMaxFilters);
static_assert(CAN_ERR_TX_TIMEOUT == 0x001 && CAN_ERR_LOSTARB == 0x002 && CAN_ERR_CRTL == 0x004 &&
              CAN_ERR_PROT == 0x008 && CAN_ERR_TRX == 0x010 && CAN_ERR_ACK == 0x020 &&
              CAN_ERR_BUSOFF == 0x040 && CAN_ERR_BUSERROR == 0x080 && CAN_ERR_RESTARTED == 0x100 &&
              CAN_ERR_CNT == 0x200);
static_assert(CAN_ERR_CRTL_RX_OVERFLOW == 0x01 && CAN_ERR_CRTL_TX_OVERFLOW == 0x02 &&
              CAN_ERR_CRTL_RX_WARNING == 0x04 && CAN_ERR_CRTL_TX_WARNING == 0x08 &&
              CAN_ERR_CRTL_RX_PASSIVE == 0x10 && CAN_ERR_CRTL_TX_PASSIVE == 0x20 &&
              CAN_ERR_CRTL_ACTIVE == 0x40);

using Clock = std::chrono::steady_clock;

bool is_down_error(int error) { return error == ENETDOWN || error == ENODEV || error == ENXIO; }

can_filter to_kernel(const CanFilter& filter) {
  can_filter out{};
  out.can_id = filter.id | (filter.format == FilterFormat::kExtended ? CAN_EFF_FLAG : 0U);
  out.can_mask = filter.mask | (filter.format != FilterFormat::kAny ? CAN_EFF_FLAG : 0U);
  return out;
}

int apply_filters(int fd, std::span<const CanFilter> filters) {
  std::vector<can_filter> kernel;
  kernel.reserve(filters.size());
  for (const CanFilter& filter : filters) kernel.push_back(to_kernel(filter));
  // An empty list (length 0) makes the kernel deliver no data frames, as documented.
  const int result =
      ::setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FILTER, kernel.empty() ? nullptr : kernel.data(),
                   static_cast<socklen_t>(kernel.size() * sizeof(can_filter)));
  return result == 0 ? 0 : errno;
}

// The interface flags (IFF_UP, ...), or nullopt if it does not exist. Any socket will do for
// SIOCGIFFLAGS; the CAN socket is at hand.
std::optional<unsigned> interface_flags(int fd, const std::string& name) {
  ifreq request{};
  std::memcpy(request.ifr_name, name.c_str(), std::min(name.size(), std::size_t{IFNAMSIZ - 1}));
  if (::ioctl(fd, SIOCGIFFLAGS, &request) != 0) return std::nullopt;
  return static_cast<unsigned short>(request.ifr_flags);
}

struct OpenedSocket {
  UniqueFd fd;
  int ifindex = 0;
};

// A raw CAN socket on `name`, configured and bound.
Result<OpenedSocket> open_socket(const std::string& name, std::span<const CanFilter> filters,
                                 int receive_buffer_bytes) {
  const std::string where = "SocketCAN interface '" + name + "'";
  OpenedSocket opened;
  opened.fd = UniqueFd(::socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW));
  if (!opened.fd.valid()) {
    const int error = errno;
    if (error == EAFNOSUPPORT || error == EPROTONOSUPPORT || error == EINVAL) {
      return Error{
          ErrorCode::kUnsupported,
          where + ": this kernel has no SocketCAN (socket(AF_CAN, CAN_RAW): " + errno_text(error) +
              "); load can-raw, use `bus: udp`, or run inside user-mode Linux "
              "(tools/uml/run_in_uml.sh)"};
    }
    return io_error(where + ": socket(AF_CAN)", error);
  }
  const int fd = opened.fd.get();
  opened.ifindex = static_cast<int>(::if_nametoindex(name.c_str()));
  if (opened.ifindex == 0) {
    return Error{ErrorCode::kNoSuchInterface, where + " does not exist (see `ip link`)"};
  }
  if (const int error = apply_filters(fd, filters); error != 0) {
    return io_error(where + ": setting CAN_RAW_FILTER", error);
  }
  const can_err_mask_t all_errors = CAN_ERR_MASK;
  if (const int error = set_option(fd, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, all_errors); error != 0) {
    return io_error(where + ": setting CAN_RAW_ERR_FILTER", error);
  }
  // Kernel receive timestamps, and a count of frames dropped because the queue was full.
  if (const int error = set_option(fd, SOL_SOCKET, SO_TIMESTAMPNS, 1); error != 0) {
    return io_error(where + ": setting SO_TIMESTAMPNS", error);
  }
  if (const int error = set_option(fd, SOL_SOCKET, SO_RXQ_OVFL, 1); error != 0) {
    return io_error(where + ": setting SO_RXQ_OVFL", error);
  }
  // Best effort: the kernel caps it at net.core.rmem_max, which is fine.
  if (receive_buffer_bytes > 0) set_option(fd, SOL_SOCKET, SO_RCVBUF, receive_buffer_bytes);
  sockaddr_can address{};
  address.can_family = AF_CAN;
  address.can_ifindex = opened.ifindex;
  if (::bind(fd, reinterpret_cast<const sockaddr*>(&address), sizeof address) != 0) {
    const int error = errno;
    if (error == ENODEV) {
      return Error{ErrorCode::kInvalidArgument, where + " is not a CAN interface"};
    }
    return io_error(where + ": bind", error);
  }
  return opened;
}

class SocketCanBus final : public CanBus {
 public:
  SocketCanBus(const BusOptions& options, std::unique_ptr<CandumpLogger> logger,
               OpenedSocket socket, Waker waker)
      : name_(options.interface),
        reconnect_interval_(std::max(options.reconnect_interval, std::chrono::milliseconds(1))),
        receive_buffer_bytes_(options.receive_buffer_bytes),
        logger_(std::move(logger)),
        waker_(std::move(waker)),
        fd_(std::move(socket.fd)),
        ifindex_(socket.ifindex),
        filters_(options.filters) {
    const auto flags = interface_flags(fd_.get(), name_);
    if (!flags || (*flags & IFF_UP) == 0) {
      std::lock_guard lock(mutex_);
      note_down_locked();
    }
  }

  Result<bool> send(const CanFrame& frame) override {
    if (auto valid = validate(frame); !valid) {
      std::lock_guard lock(mutex_);
      ++stats_.send_errors;
      return valid.error();
    }
    can_frame out{};
    out.can_id =
        frame.id | (frame.extended() ? CAN_EFF_FLAG : 0U) | (frame.remote ? CAN_RTR_FLAG : 0U);
    out.len = frame.dlc;
    const auto payload = frame.payload();
    std::copy(payload.begin(), payload.end(), out.data);
    int error = 0;
    {
      // Held across write() because receive() may replace fd_ (reconnect); the socket is
      // non-blocking, so this never waits for the bus.
      std::lock_guard lock(mutex_);
      if (::write(fd_.get(), &out, sizeof out) == static_cast<ssize_t>(sizeof out)) {
        ++stats_.frames_sent;
      } else {
        error = errno;
        ++stats_.send_errors;
        if (is_down_error(error)) note_down_locked(error == ENODEV || error == ENXIO);
      }
    }
    if (error == 0) {
      if (logger_) logger_->log(system_now_ns(), name_, frame);  // queued, never waits
      return true;
    }
    const std::string where = "SocketCAN interface '" + name_ + "'";
    if (is_down_error(error)) {
      return Error{ErrorCode::kInterfaceDown, where + " is down (" + errno_text(error) + ")"};
    }
    if (error == EAGAIN || error == EWOULDBLOCK || error == ENOBUFS) {
      return Error{ErrorCode::kBufferFull,
                   where + ": transmit queue full (" + errno_text(error) + "), retry later"};
    }
    return io_error(where + ": write", error);
  }

  Received receive(std::chrono::nanoseconds timeout) override {
    const auto deadline = deadline_after(Clock::now(), timeout);
    for (bool first = true;; first = false) {
      bool down = false;
      Clock::time_point next_check;
      {
        std::lock_guard lock(mutex_);
        if (!events_.empty()) {
          Received out;
          out.stamp = events_.front().stamp;
          out.item = events_.front();
          events_.pop_front();
          return out;
        }
        if (pending_) {
          Received out = std::move(*pending_);
          pending_.reset();
          return out;
        }
        down = state_ == BusState::kDown;
        next_check = next_check_;
      }
      const auto now = Clock::now();
      if (!first && now >= deadline) return {};
      if (down && now >= next_check) {
        check_interface();
        continue;
      }
      // While down, wait for errors only: a frame that arrives means the interface is back,
      // which check_interface() reports first (kInterfaceUp, then the frames).
      const auto until = down ? std::min(deadline, next_check) : deadline;
      pollfd requests[2]{};
      requests[0].fd = fd_.get();
      requests[0].events = down ? 0 : POLLIN;
      requests[1].fd = waker_.fd();
      requests[1].events = POLLIN;
      poll_fds(requests, 2, until == Clock::time_point::max() ? kMaxPollWait : until - now);
      if ((requests[1].revents & POLLIN) != 0 && waker_.take()) {
        Received out;
        out.woken = true;
        return out;
      }
      const short ready = requests[0].revents;
      if ((ready & POLLERR) != 0) take_socket_error();
      // Frames queued while the error came in wait until the interface is known to be back
      // (so kInterfaceDown is never followed by frames without a kInterfaceUp).
      if ((ready & POLLIN) != 0 && state() != BusState::kDown) read_one();
    }
  }

  void wake() override { waker_.wake(); }

  Result<bool> set_filters(std::span<const CanFilter> filters) override {
    if (auto valid = validate_filters(filters); !valid) return valid.error();
    std::lock_guard lock(mutex_);
    if (const int error = apply_filters(fd_.get(), filters); error != 0) {
      return io_error("SocketCAN interface '" + name_ + "': setting CAN_RAW_FILTER", error);
    }
    filters_.assign(filters.begin(), filters.end());
    return true;
  }

  BusState state() const override {
    std::lock_guard lock(mutex_);
    return state_;
  }
  BusStats stats() const override {
    BusStats out;
    {
      std::lock_guard lock(mutex_);
      out = stats_;
    }
    if (logger_) out.log_dropped = logger_->dropped();
    return out;
  }
  BusKind kind() const override { return BusKind::kSocketCan; }
  const std::string& interface() const override { return name_; }

 private:
  void push_event_locked(BusEvent event) { events_.push_back(std::move(event)); }

  // Marks the bus down (once) and queues kInterfaceDown. `unbound`: the kernel unbound the
  // socket (interface unregistered), so reconnecting needs a new one.
  void note_down_locked(bool unbound = false) {
    unbound_ = unbound_ || unbound;
    if (state_ == BusState::kDown) return;
    state_ = BusState::kDown;
    next_check_ = Clock::now() + reconnect_interval_;
    BusEvent event;
    event.kind = EventKind::kInterfaceDown;
    event.state = BusState::kDown;
    event.stamp = system_now_ns();
    push_event_locked(event);
    spdlog::warn("can {}: interface down; waiting for it to come back", name_);
  }

  // Reads and clears the socket's pending error (sk_err); 0 if none.
  int pending_socket_error() const {
    int error = 0;
    socklen_t length = sizeof error;
    if (::getsockopt(fd_.get(), SOL_SOCKET, SO_ERROR, &error, &length) != 0) return 0;
    return error;
  }

  void take_socket_error() {
    if (const int error = pending_socket_error(); error != 0) handle_error(error, "socket error");
  }

  void handle_error(int error, const char* what) {
    if (is_down_error(error)) {
      std::lock_guard lock(mutex_);
      note_down_locked(error == ENODEV || error == ENXIO);
      return;
    }
    if (error == EAGAIN || error == EWOULDBLOCK || error == EINTR) return;
    if (auto suppressed = io_log_limit_.allow(system_now_ns())) {
      spdlog::warn("can {}: {}: {}{}", name_, what, errno_text(error),
                   suppressed_note(*suppressed));
    }
  }

  // Receive thread, while down: is the interface back? Reopens the socket if the kernel unbound
  // it or the name now belongs to a new interface.
  void check_interface() {
    {
      std::lock_guard lock(mutex_);
      next_check_ = Clock::now() + reconnect_interval_;
    }
    // The error the kernel left when the interface went down (or when the socket was bound to
    // a down interface) belongs to the outage being checked: clear it first, so it does not
    // read as a new one once we are up. ENODEV means the socket lost its binding. An outage
    // that starts after this point sets a fresh error.
    if (const int error = pending_socket_error(); error == ENODEV || error == ENXIO) {
      std::lock_guard lock(mutex_);
      unbound_ = true;
    }
    const int ifindex = static_cast<int>(::if_nametoindex(name_.c_str()));
    const auto flags = interface_flags(fd_.get(), name_);
    if (ifindex == 0 || !flags || (*flags & IFF_UP) == 0) return;
    std::unique_lock lock(mutex_);
    if (unbound_ || ifindex != ifindex_) {
      const std::vector<CanFilter> filters = filters_;
      lock.unlock();
      auto fresh = open_socket(name_, filters, receive_buffer_bytes_);
      if (!fresh) {
        if (auto suppressed = io_log_limit_.allow(system_now_ns())) {
          spdlog::warn("can {}: reconnecting failed: {}{}", name_, fresh.error().message,
                       suppressed_note(*suppressed));
        }
        return;
      }
      lock.lock();
      // Filters may have changed while the lock was released: apply the latest.
      if (filters_ != filters) apply_filters(fresh.value().fd.get(), filters_);
      fd_ = std::move(fresh.value().fd);
      ifindex_ = fresh.value().ifindex;
      unbound_ = false;
      last_drop_count_ = 0;
    }
    state_ = BusState::kErrorActive;
    BusEvent event;
    event.kind = EventKind::kInterfaceUp;
    event.state = state_;
    event.stamp = system_now_ns();
    push_event_locked(event);
    spdlog::info("can {}: interface up again", name_);
  }

  // Reads one frame: a data/remote frame goes to pending_, an error frame becomes events.
  void read_one() {
    can_frame in{};
    ControlInfo info;
    bool truncated = false;
    const ssize_t size = receive_one(fd_.get(), &in, sizeof in, info, truncated);
    if (size < 0) {
      handle_error(errno, "recvmsg");
      return;
    }
    const TimeNs stamp = info.stamp.value_or(system_now_ns());
    std::unique_lock lock(mutex_);
    if (info.drop_count && *info.drop_count != last_drop_count_) {
      // The counter is the socket's total (it wraps at 2^32; unsigned subtraction copes).
      const std::uint32_t lost = *info.drop_count - last_drop_count_;
      last_drop_count_ = *info.drop_count;
      stats_.dropped += lost;
      BusEvent event;
      event.kind = EventKind::kFramesDropped;
      event.state = state_;
      event.stamp = stamp;
      event.dropped = lost;
      push_event_locked(event);
    }
    if (truncated || size != static_cast<ssize_t>(sizeof in) || in.len > CAN_MAX_DLEN) {
      ++stats_.malformed;
      return;
    }
    if ((in.can_id & CAN_ERR_FLAG) != 0) {
      ++stats_.error_frames;
      std::array<std::uint8_t, 8> data{};
      std::copy(std::begin(in.data), std::end(in.data), data.begin());
      const std::uint32_t classes = in.can_id & CAN_ERR_MASK;
      // A down interface stays down whatever the controller says; the events still go out.
      for (BusEvent& event : decode_error_frame(classes, data, state_, stamp)) {
        if (state_ != BusState::kDown) state_ = event.state;
        event.state = state_;
        push_event_locked(event);
      }
      lock.unlock();  // the logger has a lock of its own; nothing under ours but our state
      if (logger_) logger_->log_error(stamp, name_, classes, data);
      return;
    }
    CanFrame frame;
    frame.format = (in.can_id & CAN_EFF_FLAG) != 0 ? IdFormat::kExtended : IdFormat::kStandard;
    frame.id = in.can_id & (frame.extended() ? CAN_EFF_MASK : CAN_SFF_MASK);
    frame.remote = (in.can_id & CAN_RTR_FLAG) != 0;
    frame.dlc = in.len;
    if (!frame.remote) std::copy(in.data, in.data + in.len, frame.data.begin());
    ++stats_.frames_received;
    Received out;
    out.stamp = stamp;
    out.item = frame;
    pending_ = std::move(out);
    lock.unlock();
    if (logger_) logger_->log(stamp, name_, frame);
  }

  const std::string name_;
  const std::chrono::milliseconds reconnect_interval_;
  const int receive_buffer_bytes_;
  const std::unique_ptr<CandumpLogger> logger_;
  const Waker waker_;

  mutable std::mutex mutex_;  // guards everything below; fd_ is replaced only by receive()
  UniqueFd fd_;
  int ifindex_ = 0;
  bool unbound_ = false;
  std::vector<CanFilter> filters_;
  BusState state_ = BusState::kErrorActive;
  std::deque<BusEvent> events_;
  std::optional<Received> pending_;  // a frame read after events it must not overtake
  BusStats stats_;
  std::uint32_t last_drop_count_ = 0;
  Clock::time_point next_check_{};
  log::RateLimiter io_log_limit_{10 * kNanosecondsPerSecond};
};

}  // namespace

Result<std::unique_ptr<CanBus>> open_socketcan(const BusOptions& options,
                                               std::unique_ptr<CandumpLogger> logger) {
  auto socket = open_socket(options.interface, options.filters, options.receive_buffer_bytes);
  if (!socket) return socket.error();
  auto waker = Waker::create("SocketCAN interface '" + options.interface + "'");
  if (!waker) return waker.error();
  return std::unique_ptr<CanBus>(new SocketCanBus(
      options, std::move(logger), std::move(socket.value()), std::move(waker.value())));
}

}  // namespace react::can::detail
