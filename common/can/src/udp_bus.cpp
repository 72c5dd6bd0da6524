// The user-space CAN bus over UDP on loopback, for hosts without kernel CAN.
//
// Every bus object of one name binds a UDP socket to the same broadcast (or multicast) address
// and port with SO_REUSEADDR, so the kernel hands each datagram sent there to all of them: the
// broadcast medium of a CAN bus. Each object has a random sender id and skips datagrams that
// carry its own, which gives SocketCAN's default "others see my frames, I do not". Filters are
// the same rule as the kernel's (matches()), applied here. Everything received is validated
// (udp_wire.hpp); what fails is counted and logged at a limited rate, never trusted.
//
// Error frames (inject_error) travel as SocketCAN's do and are decoded by the same
// decode_error_frame into the same events and state changes, so a simulator can put a driver
// through bus-off and error passive without kernel CAN. The mutex is only held for queue and
// counter updates: sendto() on the non-blocking socket and the candump log (a queue with its
// own writer thread) run outside it. wake() is an eventfd in receive()'s poll set.
//
// The multicast loop and broadcast on loopback hand a sender its own datagrams too. A socket
// filter (classic BPF) drops those in the kernel, by the sender id, so that a participant's own
// frames never wake it: with the CiA 402 driver and its two drives that is about half of what
// each of them would read.
// The check in read_one() stays, for a kernel that refuses the filter.

#include <arpa/inet.h>
#include <linux/filter.h>
#include <netinet/in.h>
#include <spdlog/spdlog.h>

#include <atomic>
#include <deque>
#include <mutex>
#include <random>
#include <vector>

#include "posix.hpp"
#include "react/can/bus.hpp"
#include "react/can/udp_wire.hpp"
#include "react/log/logging.hpp"

namespace react::can::detail {
namespace {

bool is_multicast(in_addr address) { return (ntohl(address.s_addr) >> 28) == 0xE; }
// lo is 127.0.0.1/8: its one broadcast address. Any other 127.x.y.255 is a local unicast
// address, which the kernel hands to one of the bound sockets only (not a bus).
bool is_loopback_broadcast(in_addr address) { return ntohl(address.s_addr) == 0x7FFFFFFFU; }

std::uint64_t random_sender_id() {
  std::random_device device;
  return (std::uint64_t{device()} << 32) ^ device();
}

// Drops the datagrams whose sender id is `sender` (udp_wire.hpp: 8 bytes at offset 16, network
// byte order); passes everything else, short datagrams included (read_one() rejects them with a
// reason). The filter sees the datagram after its 8-byte UDP header. 0 or the errno.
int attach_echo_filter(int fd, std::uint64_t sender) {
  constexpr std::uint32_t kSender = 8 + 16;  // UDP header + offset in the datagram
  const auto high = static_cast<std::uint32_t>(sender >> 32);
  const auto low = static_cast<std::uint32_t>(sender & 0xFFFFFFFFU);
  sock_filter code[] = {
      BPF_STMT(BPF_LD | BPF_W | BPF_LEN, 0),
      BPF_JUMP(BPF_JMP | BPF_JGE | BPF_K, kSender + 8, 0, 5),  // shorter: pass
      BPF_STMT(BPF_LD | BPF_W | BPF_ABS, kSender),
      BPF_JUMP(BPF_JMP | BPF_JEQ | BPF_K, high, 0, 3),  // another sender: pass
      BPF_STMT(BPF_LD | BPF_W | BPF_ABS, kSender + 4),
      BPF_JUMP(BPF_JMP | BPF_JEQ | BPF_K, low, 0, 1),  // another sender: pass
      BPF_STMT(BPF_RET | BPF_K, 0),                    // ours: drop
      BPF_STMT(BPF_RET | BPF_K, 0xFFFFFFFFU),          // pass, whole
  };
  sock_fprog program{};
  program.len = static_cast<unsigned short>(std::size(code));
  program.filter = code;
  return set_option(fd, SOL_SOCKET, SO_ATTACH_FILTER, program);
}

class UdpBus final : public CanBus {
 public:
  UdpBus(const BusOptions& options, std::unique_ptr<CandumpLogger> logger, UniqueFd fd,
         sockaddr_in destination, Waker waker, std::uint64_t sender, bool echo_filtered)
      : name_(options.interface),
        hash_(bus_hash(options.interface)),
        sender_(sender),
        logger_(std::move(logger)),
        fd_(std::move(fd)),
        destination_(destination),
        waker_(std::move(waker)),
        echo_filtered_(echo_filtered),
        filters_(options.filters) {}

  Result<bool> send(const CanFrame& frame) override { return send_batch({&frame, 1}); }

  // Up to FrameBatch::kCapacity frames per datagram (udp_wire.hpp: version 1 for one frame,
  // version 2 for more), each datagram whole or not at all.
  Result<bool> send_batch(std::span<const CanFrame> frames) override {
    if (auto valid = validate_batch(frames); !valid) {
      std::lock_guard lock(mutex_);
      stats_.send_errors += frames.size();
      return valid.error();
    }
    Datagram datagram;
    datagram.bus_hash = hash_;
    datagram.sender = sender_;
    for (std::size_t first = 0; first < frames.size(); first += FrameBatch::kCapacity) {
      const auto part = frames.subspan(
          first, std::min<std::size_t>(FrameBatch::kCapacity, frames.size() - first));
      datagram.frames.clear();
      for (const CanFrame& frame : part) datagram.frames.push_back(frame);
      const int error = send_datagram(datagram);
      {
        std::lock_guard lock(mutex_);
        if (error == 0) {
          stats_.frames_sent += part.size();
        } else {
          stats_.send_errors += frames.size() - first;
        }
      }
      if (error != 0) return send_error(error);
      if (logger_) {
        const TimeNs stamp = system_now_ns();
        for (const CanFrame& frame : part) logger_->log(stamp, name_, frame);  // queued
      }
    }
    return true;
  }

  Result<bool> inject_error(const ErrorFrame& frame) override {
    if (auto valid = validate_error_frame(frame); !valid) {
      Error error = valid.error();
      error.message = "UDP CAN bus '" + name_ + "': " + error.message;
      return error;
    }
    Datagram datagram;
    datagram.bus_hash = hash_;
    datagram.sender = sender_;
    datagram.error = frame;
    if (const int error = send_datagram(datagram); error != 0) return send_error(error);
    if (logger_) logger_->log_error(system_now_ns(), name_, frame.classes, frame.data);
    return true;
  }

  Received receive(std::chrono::nanoseconds timeout) override {
    using Clock = SteadyClock;
    const auto deadline = deadline_after(Clock::now(), timeout);
    for (bool first = true;; first = false) {
      {
        std::lock_guard lock(mutex_);
        if (!events_.empty()) {
          Received out;
          out.stamp = events_.front().stamp;
          out.item = events_.front();
          events_.pop_front();
          return out;
        }
        if (pending_next_ < pending_.size()) {
          Received out;
          out.stamp = pending_stamp_;
          out.item = pending_[pending_next_++];
          return out;
        }
      }
      const auto now = Clock::now();
      if (!first && now >= deadline) return {};
      pollfd requests[2]{};
      requests[0].fd = fd_.get();
      requests[0].events = POLLIN;
      requests[1].fd = waker_.fd();
      requests[1].events = POLLIN;
      poll_fds(requests, 2, deadline == Clock::time_point::max() ? kMaxPollWait : deadline - now);
      if ((requests[1].revents & POLLIN) != 0 && waker_.take()) {
        Received out;
        out.woken = true;
        return out;
      }
      if ((requests[0].revents & POLLIN) != 0) read_one();
    }
  }

  void wake() override { waker_.wake(); }

  Result<bool> set_filters(std::span<const CanFilter> filters) override {
    if (auto valid = validate_filters(filters); !valid) return valid.error();
    std::lock_guard lock(mutex_);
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
  BusKind kind() const override { return BusKind::kUdp; }
  const std::string& interface() const override { return name_; }

 private:
  // sendto() without blocking; 0 or the errno.
  int send_datagram(const Datagram& datagram) {
    const EncodedDatagram encoded = encode_datagram(datagram);
    // Counted before it can come back (loopback may drop the echo before sendto() returns), so
    // that read_one() never takes an echo for a lost frame.
    if (echo_filtered_) own_sent_.fetch_add(1);
    const ssize_t sent =
        ::sendto(fd_.get(), encoded.bytes.data(), encoded.size, MSG_DONTWAIT,
                 reinterpret_cast<const sockaddr*>(&destination_), sizeof destination_);
    const int error =
        sent == static_cast<ssize_t>(encoded.size) ? 0 : (sent < 0 ? errno : EMSGSIZE);
    if (error != 0 && echo_filtered_) own_sent_.fetch_sub(1);
    return error;
  }

  Error send_error(int error) const {
    if (error == EAGAIN || error == EWOULDBLOCK || error == ENOBUFS) {
      return Error{ErrorCode::kBufferFull,
                   "UDP CAN bus '" + name_ + "': send buffer full, retry later"};
    }
    return io_error("UDP CAN bus '" + name_ + "': sendto", error);
  }

  void read_one() {
    // One byte more than the largest datagram, so an oversized one shows up as too long.
    std::array<std::uint8_t, kMaxDatagramSize + 1> buffer;
    ControlInfo info;
    bool truncated = false;
    const ssize_t size = receive_one(fd_.get(), buffer.data(), buffer.size(), info, truncated);
    if (size < 0) {
      const int error = errno;
      if (error != EAGAIN && error != EWOULDBLOCK && error != EINTR) {
        warn_limited("recvmsg: " + errno_text(error));
      }
      return;
    }
    const TimeNs stamp = info.stamp.value_or(system_now_ns());
    std::unique_lock lock(mutex_);
    // The kernel's drop count (SO_RXQ_OVFL) includes the echo filter's drops, one per datagram
    // we sent: what is left are frames a full queue lost. Echoes on their way make it smaller for
    // a moment, never larger; mod 2^32 like the kernel's counter.
    const std::uint32_t queue_drops =
        info.drop_count ? *info.drop_count - own_sent_.load() : reported_drops_;
    if (const auto lost = static_cast<std::int32_t>(queue_drops - reported_drops_); lost > 0) {
      reported_drops_ = queue_drops;
      stats_.dropped += static_cast<std::uint64_t>(lost);
      BusEvent event;
      event.kind = EventKind::kFramesDropped;
      event.state = state_;
      event.stamp = stamp;
      event.dropped = static_cast<std::uint64_t>(lost);
      events_.push_back(event);
    }
    if (truncated) {
      ++stats_.malformed;
      warn_limited_locked("datagram of more than " + std::to_string(kMaxDatagramSize) +
                          " bytes rejected");
      return;
    }
    auto decoded = decode_datagram(
        std::span<const std::uint8_t>(buffer.data(), static_cast<std::size_t>(size)));
    if (!decoded) {
      ++stats_.malformed;
      warn_limited_locked(decoded.error().message);
      return;
    }
    const Datagram& datagram = decoded.value();
    if (datagram.bus_hash != hash_) {
      ++stats_.foreign;
      return;
    }
    if (datagram.sender == sender_) {  // our own frame, looped back past the echo filter
      ++stats_.looped_back;
      return;
    }
    if (datagram.error) {
      // As on SocketCAN: error frames pass whatever the data filters say.
      ++stats_.error_frames;
      for (BusEvent& event : decode_error_frame(*datagram.error, state_, stamp)) {
        state_ = event.state;
        events_.push_back(event);
      }
      lock.unlock();
      if (logger_) {
        logger_->log_error(stamp, name_, datagram.error->classes, datagram.error->data);
      }
      return;
    }
    // receive() reads the next datagram only when it has returned every frame of the last one.
    pending_.clear();
    pending_next_ = 0;
    pending_stamp_ = stamp;
    for (const CanFrame& frame : datagram.frames) {
      if (matches_any(filters_, frame)) {
        pending_.push_back(frame);
      } else {
        ++stats_.filtered;
      }
    }
    stats_.frames_received += pending_.size();
    lock.unlock();
    if (logger_) {
      for (const CanFrame& frame : pending_) logger_->log(stamp, name_, frame);
    }
  }

  void warn_limited(const std::string& message) {
    std::lock_guard lock(mutex_);
    warn_limited_locked(message);
  }
  void warn_limited_locked(const std::string& message) {
    if (auto suppressed = log_limit_.allow(system_now_ns())) {
      spdlog::warn("can {} (udp): {}{}", name_, message, suppressed_note(*suppressed));
    }
  }

  const std::string name_;
  const std::uint64_t hash_;
  const std::uint64_t sender_;
  const std::unique_ptr<CandumpLogger> logger_;
  const UniqueFd fd_;
  const sockaddr_in destination_;
  const Waker waker_;
  const bool echo_filtered_;                // attach_echo_filter() succeeded
  std::atomic<std::uint32_t> own_sent_{0};  // datagrams sent, while echo_filtered_ (mod 2^32)

  mutable std::mutex mutex_;  // guards everything below
  std::vector<CanFilter> filters_;
  BusState state_ = BusState::kErrorActive;  // from the error frames received
  std::deque<BusEvent> events_;
  FrameBatch pending_;  // the last datagram's frames that passed the filters, behind events_
  std::size_t pending_next_ = 0;  // the next of them receive() returns
  TimeNs pending_stamp_ = 0;      // their reception time
  BusStats stats_;
  std::uint32_t reported_drops_ = 0;  // lost frames reported so far (kFramesDropped)
  log::RateLimiter log_limit_{10 * kNanosecondsPerSecond};
};

}  // namespace

Result<std::unique_ptr<CanBus>> open_udp(const BusOptions& options,
                                         std::unique_ptr<CandumpLogger> logger) {
  const std::string where = "UDP CAN bus '" + options.interface + "'";
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_port =
      htons(options.udp.port != 0 ? options.udp.port : default_udp_port(options.interface));
  if (::inet_pton(AF_INET, options.udp.address.c_str(), &address.sin_addr) != 1) {
    return Error{ErrorCode::kInvalidArgument,
                 where + ": udp.address '" + options.udp.address + "' is not an IPv4 address"};
  }
  const bool multicast = is_multicast(address.sin_addr);
  // A unicast address would give each datagram to one socket only: not a bus.
  if (!multicast && (ntohl(address.sin_addr.s_addr) & 0xFF) != 0xFF) {
    return Error{ErrorCode::kInvalidArgument,
                 where + ": udp.address '" + options.udp.address +
                     "' is neither a broadcast address (x.x.x.255) nor multicast (224.0.0.0/4)"};
  }
  // A broadcast address outside 127/8 is some network's: the robot's motor frames would go out
  // to its LAN. Multicast is always joined on loopback with TTL 0 (below), so it stays home.
  if (!multicast && !is_loopback_broadcast(address.sin_addr) && !options.udp.allow_non_loopback) {
    const bool in_loopback_net = (ntohl(address.sin_addr.s_addr) >> 24) == 127;
    return Error{
        ErrorCode::kInvalidArgument,
        where + ": udp.address '" + options.udp.address +
            (in_loopback_net ? "' is not loopback's broadcast address (one socket would get each "
                               "datagram): use 127.255.255.255 or a multicast group"
                             : "' is not on loopback: its datagrams would leave the host; use "
                               "127.255.255.255 or a multicast group, or set "
                               "udp.allow_non_loopback")};
  }

  UniqueFd fd(::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0));
  if (!fd.valid()) return io_error(where + ": socket", errno);
  const int s = fd.get();
  // Every participant binds the same address and port; SO_REUSEADDR lets them, and for
  // broadcast and multicast datagrams the kernel delivers to each of them.
  if (const int error = set_option(s, SOL_SOCKET, SO_REUSEADDR, 1); error != 0) {
    return io_error(where + ": SO_REUSEADDR", error);
  }
  if (const int error = set_option(s, SOL_SOCKET, SO_BROADCAST, 1); error != 0) {
    return io_error(where + ": SO_BROADCAST", error);
  }
  set_option(s, SOL_SOCKET, SO_TIMESTAMPNS, 1);
  set_option(s, SOL_SOCKET, SO_RXQ_OVFL, 1);
  if (options.receive_buffer_bytes > 0) {
    set_option(s, SOL_SOCKET, SO_RCVBUF, options.receive_buffer_bytes);
  }
  // Binding to the group/broadcast address itself (not INADDR_ANY) keeps unicast traffic that
  // happens to hit the port out of this socket.
  if (::bind(s, reinterpret_cast<const sockaddr*>(&address), sizeof address) != 0) {
    return io_error(
        where + ": bind " + options.udp.address + ":" + std::to_string(ntohs(address.sin_port)),
        errno);
  }
  if (multicast) {
    in_addr loopback{};
    loopback.s_addr = htonl(INADDR_LOOPBACK);
    ip_mreq membership{};
    membership.imr_multiaddr = address.sin_addr;
    membership.imr_interface = loopback;
    if (const int error = set_option(s, IPPROTO_IP, IP_ADD_MEMBERSHIP, membership); error != 0) {
      return io_error(where + ": joining " + options.udp.address + " on loopback", error);
    }
    if (const int error = set_option(s, IPPROTO_IP, IP_MULTICAST_IF, loopback); error != 0) {
      return io_error(where + ": IP_MULTICAST_IF loopback", error);
    }
    // Delivered locally by the multicast loop; TTL 0 keeps it from going out on any wire.
    set_option(s, IPPROTO_IP, IP_MULTICAST_LOOP, static_cast<unsigned char>(1));
    set_option(s, IPPROTO_IP, IP_MULTICAST_TTL, static_cast<unsigned char>(0));
  }
  const std::uint64_t sender = random_sender_id();
  const int filter_error = attach_echo_filter(s, sender);
  if (filter_error != 0) {
    spdlog::warn("{}: no echo filter ({}): its own frames are read back and skipped", where,
                 errno_text(filter_error));
  }
  auto waker = Waker::create(where);
  if (!waker) return waker.error();
  return std::unique_ptr<CanBus>(new UdpBus(options, std::move(logger), std::move(fd), address,
                                            std::move(waker.value()), sender, filter_error == 0));
}

}  // namespace react::can::detail
