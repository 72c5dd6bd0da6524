#pragma once

#include <chrono>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "react/can/candump.hpp"
#include "react/can/error.hpp"
#include "react/can/event.hpp"
#include "react/can/filter.hpp"
#include "react/can/frame.hpp"
#include "react/core/time.hpp"

// The CAN bus a driver talks to: one interface, two implementations chosen by configuration.
//
// - SocketCAN: a raw CAN socket on a kernel interface (can0, vcan0, ...). Filters run in the
//   kernel, error frames are enabled and decoded into BusEvents, the interface going down or
//   vanishing is reported and the bus reconnects when it is back.
// - UDP: a user-space bus for hosts without kernel CAN. Each frame (or batch, send_batch) is one
//   datagram sent to a
//   broadcast (default 127.255.255.255) or multicast address on loopback, on a port derived from
//   the bus name, so every bus object of that name, in any process on the host (in one network
//   namespace: not across docker containers without host networking), receives it. Error
//   frames travel too (inject_error), so simulators can produce bus-off and error passive.
//
// Both give SocketCAN's default semantics: every other participant receives each frame sent,
// the sender does not receive its own (no CAN_RAW_RECV_OWN_MSGS), frames from one sender
// arrive in order, and filters select what receive() returns.
namespace react::can {

enum class BusKind : std::uint8_t {
  kSocketCan,  // "socketcan"
  kUdp,        // "udp"
};

std::string_view to_string(BusKind kind);

// Where the UDP bus sends its datagrams.
struct UdpOptions {
  // IPv4 address the datagrams go to and the bus sockets bind to: loopback's broadcast address
  // 127.255.255.255 (default; works without the MULTICAST flag on lo) or a multicast group
  // (224.0.0.0/4, always joined on loopback with TTL 0). Other addresses are refused: another
  // 127.x.y.255 is a unicast address on lo (one socket would get each datagram), and a
  // broadcast address elsewhere leaves the host (see allow_non_loopback).
  std::string address = "127.255.255.255";
  // UDP port; 0 (default) derives it from the bus name: default_udp_port(name).
  std::uint16_t port = 0;
  // Allows any broadcast address (x.x.x.255, an interface's broadcast address), whose datagrams
  // leave the host: on a robot's LAN that broadcasts every motor frame to the LAN. Default
  // false; only for a deliberate bus between hosts or containers.
  bool allow_non_loopback = false;
};

// How to open a bus. Set fields one by one (GCC 12 warns about designated initialisers that
// leave fields out).
struct BusOptions {
  BusKind kind = BusKind::kSocketCan;  // default socketcan
  // Required. SocketCAN: the kernel interface, 1..15 characters, no '/', ':' or whitespace.
  // UDP: the bus name, 1..64 characters, no whitespace; buses with one name form one bus.
  std::string interface;
  // Receive filters (see filter.hpp); default: one filter that accepts every frame.
  std::vector<CanFilter> filters = {CanFilter::all()};
  // SocketCAN: how often receive() looks for an interface that is down to come back; default
  // 100 ms.
  std::chrono::milliseconds reconnect_interval{100};
  // If not empty, every frame sent and received (and every error frame) is appended to this
  // file in candump's log format (candump.hpp); default empty (no log). A writer thread of its
  // own writes it: send() and receive() never wait for the file; lines the file cannot take in
  // time are dropped and counted (BusStats::log_dropped).
  std::string log_file;
  // The log's queue and flush interval (candump.hpp); only with log_file.
  CandumpLoggerOptions log_options;
  // Socket receive buffer in bytes (SO_RCVBUF, capped by net.core.rmem_max); 0 keeps the
  // system default. Default 1 MiB: room for a few thousand frames if the reader stalls.
  int receive_buffer_bytes = 1 << 20;
  UdpOptions udp;  // only for kind == kUdp
};

// What one receive() yields: a frame, an event, or nothing (timed out, or woken by wake()).
struct Received {
  // Reception time in system clock ns (the kernel's timestamp of the datagram or frame), the
  // project's stamp clock (DESIGN.md "Time and frames"), for logs and for matching with other
  // stamps. The system clock jumps (NTP steps, PTP corrections): protocol timeouts (SDO,
  // heartbeat, stall detection) must use a steady clock or the caller's clock, never
  // differences of these stamps. 0 when nothing was received.
  TimeNs stamp = 0;
  std::variant<std::monostate, CanFrame, BusEvent> item;
  // True when receive() returned early because of wake() (item is empty, so timed_out() is
  // true as well: code that does not care treats it as a timeout).
  bool woken = false;

  // Nothing was received: the timeout passed, or wake() ended the wait (see woken).
  bool timed_out() const { return item.index() == 0; }
  const CanFrame* frame() const { return std::get_if<CanFrame>(&item); }
  const BusEvent* event() const { return std::get_if<BusEvent>(&item); }
};

// Counters since the bus was opened.
struct BusStats {
  std::uint64_t frames_sent = 0;      // frames send() and send_batch() sent
  std::uint64_t frames_received = 0;  // frames receive() returned
  std::uint64_t send_errors = 0;      // frames send() and send_batch() did not send (invalid
                                      //   frames included)
  std::uint64_t error_frames = 0;     // error frames received and decoded into events
  std::uint64_t dropped = 0;          // frames lost to a full receive queue (SO_RXQ_OVFL; UDP:
                                      //   datagrams, each one frame or a batch)
  std::uint64_t malformed = 0;        // rejected input: UDP datagrams failing validation,
                                      //   kernel frames with a DLC above 8
  std::uint64_t foreign = 0;          // UDP: datagrams of another bus that shares the port
  std::uint64_t filtered = 0;         // UDP: frames the user-space filters dropped
  std::uint64_t looped_back = 0;      // UDP: own frames read back (0 while the kernel's echo
                                      //   filter drops them, see udp_bus.cpp)
  std::uint64_t log_dropped = 0;      // candump log lines dropped: the file did not keep up
};

// One CAN bus. send() may be called from one thread while another is in receive();
// set_filters(), state(), stats() and wake() from any thread. Only one thread may receive at a
// time.
class CanBus {
 public:
  virtual ~CanBus() = default;
  CanBus(const CanBus&) = delete;
  CanBus& operator=(const CanBus&) = delete;

  // Sends one frame without blocking, neither on the socket nor on the log file. Errors:
  // kInvalidArgument (validate() failed), kInterfaceDown (SocketCAN interface down or gone: the
  // bus reconnects, retry later), kBufferFull (transmit queue full: retry later), kIo.
  virtual Result<bool> send(const CanFrame& frame) = 0;

  // Sends `frames` in order without blocking, as send() would one by one, in as few
  // transmissions as the transport allows: the UDP bus puts up to FrameBatch::kCapacity frames
  // in one datagram (udp_wire.hpp, version 2), so what a node sends at one instant costs one
  // system call and one wake-up of each receiver instead of one per frame. The default (and
  // SocketCAN, where every frame is its own write) sends them one by one. Every frame is
  // validated first: an invalid one fails the batch with kInvalidArgument naming its index, and
  // nothing is sent. Otherwise the first failure ends it with send()'s errors; the frames before
  // it may have been sent (one by one) or not (UDP: a datagram goes out whole or not at all).
  // An empty batch sends nothing and succeeds.
  virtual Result<bool> send_batch(std::span<const CanFrame> frames);

  // Waits up to `timeout` (0: just look) for the next frame that passes the filters or the next
  // event, and returns it; Received::timed_out() if neither came. Events queue up in order with
  // the frames, so none is lost. On SocketCAN this is also where a down interface is noticed and
  // a returning one reconnected: call it regularly. Any timeout works: negative means 0, and
  // one too long to add to the clock (nanoseconds::max()) waits until something comes or
  // wake() is called.
  virtual Received receive(std::chrono::nanoseconds timeout) = 0;

  // Ends a receive() that is waiting, from another thread (shutdown): it returns promptly with
  // Received::woken. A wake() while no receive() waits is kept: the next receive() returns
  // woken without waiting, so a wake() just before the wait is not lost. Several wake()s before
  // a receive() count as one. The SocketCAN and UDP buses implement it with an eventfd in the
  // poll set; the default does nothing, which suits a bus whose receive() never waits.
  virtual void wake() {}

  // Injects an error frame, as a controller would report it, for the bus's other participants:
  // each of them decodes it (decode_error_frame) into events and changes its state(), exactly as
  // SocketCAN does with a kernel error frame; this bus itself sees nothing (as with send()).
  // For simulators and tests: see error_passive_frame(), bus_off_frame(), restarted_frame().
  // The UDP bus implements it (the frame is logged like a sent one); the default, and SocketCAN
  // (where error frames come from the controller), return kUnsupported. kInvalidArgument for
  // classes outside 1..0x1FFFFFFF.
  virtual Result<bool> inject_error(const ErrorFrame& /*frame*/) {
    return Error{ErrorCode::kUnsupported, std::string(to_string(kind())) + " CAN bus '" +
                                              interface() + "': cannot inject error frames"};
  }

  // Replaces the receive filters (validate_filters() rules); an empty list receives no frames.
  // Frames already queued may still have passed the old filters.
  virtual Result<bool> set_filters(std::span<const CanFilter> filters) = 0;

  virtual BusState state() const = 0;
  virtual BusStats stats() const = 0;
  virtual BusKind kind() const = 0;
  // The interface (SocketCAN) or bus name (UDP) it was opened with.
  virtual const std::string& interface() const = 0;

 protected:
  CanBus() = default;
};

// Opens the bus `options` describe. Errors name the interface and what failed:
// kInvalidArgument (bad name, filters, address), kUnsupported (SocketCAN on a kernel without
// AF_CAN), kNoSuchInterface, kIo (e.g. the UDP port is taken, the log file cannot be opened).
// A SocketCAN interface that exists but is down opens fine: the first receive() reports
// kInterfaceDown.
Result<std::unique_ptr<CanBus>> open_bus(const BusOptions& options);

// The UDP port a bus name maps to when UdpOptions::port is 0: kUdpPortBase + (FNV-1a of the
// name) % kUdpPortCount. The range lies above Linux's ephemeral ports (32768..60999) and the
// ports of DDS domains 0..213, so it rarely meets another protocol; buses whose names map to
// the same port still stay apart (each datagram carries a hash of its bus name).
inline constexpr std::uint16_t kUdpPortBase = 61000;
inline constexpr std::uint16_t kUdpPortCount = 4000;
std::uint16_t default_udp_port(std::string_view bus_name);

}  // namespace react::can
