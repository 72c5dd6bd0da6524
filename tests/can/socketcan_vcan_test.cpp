// SocketCAN on real vcan interfaces. Needs a kernel with CAN and root (it takes interfaces down
// and up): CTest runs it through tools/uml/run_in_uml.sh, natively where the host has vcan and
// inside user-mode Linux where it has not. REACT_VCAN_INTERFACES names two vcan interfaces
// (default "vcan0,vcan1") that exist and are up when it starts.

#include <gtest/gtest.h>
#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <thread>

#include "child_process.hpp"
#include "react/can/bus.hpp"
#include "react/can/candump.hpp"
#include "test_util.hpp"

namespace react::can {
namespace {

using namespace test;

std::vector<std::string> vcan_interfaces() {
  const char* env = std::getenv("REACT_VCAN_INTERFACES");
  std::stringstream list(env != nullptr && *env != '\0' ? env : "vcan0,vcan1");
  std::vector<std::string> names;
  for (std::string name; std::getline(list, name, ',');) {
    if (!name.empty()) names.push_back(name);
  }
  return names;
}

int shell(const std::string& command) { return std::system((command + " 2>&1").c_str()); }

// The full path of a program on PATH (posix_spawn does not search), or "".
std::string find_program(const std::string& name) {
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path != nullptr ? path : "/usr/bin:/bin");
  for (std::string dir; std::getline(dirs, dir, ':');) {
    const std::string candidate = dir + "/" + name;
    if (::access(candidate.c_str(), X_OK) == 0) return candidate;
  }
  return "";
}

// A plain raw CAN socket, to inject what CanBus cannot send (error frames).
class RawSocket {
 public:
  explicit RawSocket(const std::string& interface) {
    fd_ = ::socket(PF_CAN, SOCK_RAW, CAN_RAW);
    sockaddr_can address{};
    address.can_family = AF_CAN;
    address.can_ifindex = static_cast<int>(::if_nametoindex(interface.c_str()));
    ok_ = fd_ >= 0 && address.can_ifindex != 0 &&
          ::bind(fd_, reinterpret_cast<sockaddr*>(&address), sizeof address) == 0;
  }
  ~RawSocket() {
    if (fd_ >= 0) ::close(fd_);
  }
  bool ok() const { return ok_; }
  bool send_error(std::uint32_t classes, const std::array<std::uint8_t, 8>& data) {
    can_frame frame{};
    frame.can_id = CAN_ERR_FLAG | classes;
    frame.len = CAN_ERR_DLC;
    std::copy(data.begin(), data.end(), frame.data);
    return ::write(fd_, &frame, sizeof frame) == static_cast<ssize_t>(sizeof frame);
  }

 private:
  int fd_ = -1;
  bool ok_ = false;
};

class Vcan : public ::testing::Test {
 protected:
  void SetUp() override {
    names_ = vcan_interfaces();
    ASSERT_GE(names_.size(), 2U) << "REACT_VCAN_INTERFACES must name two vcan interfaces";
    const int probe = ::socket(PF_CAN, SOCK_RAW, CAN_RAW);
    ASSERT_GE(probe, 0) << "this kernel has no SocketCAN: run this binary through "
                           "tools/uml/run_in_uml.sh (ctest -L can_vcan does)";
    ::close(probe);
    // Every test leaves the interfaces up; make sure of it in case one failed halfway.
    for (const std::string& name : names_) {
      if (::if_nametoindex(name.c_str()) == 0) {
        ASSERT_EQ(shell("ip link add dev " + name + " type vcan"), 0);
      }
      ASSERT_EQ(shell("ip link set dev " + name + " up"), 0) << name;
    }
  }

  BusOptions options(const std::string& name) const {
    BusOptions o;
    o.kind = BusKind::kSocketCan;
    o.interface = name;
    o.reconnect_interval = 20ms;
    return o;
  }
  std::unique_ptr<CanBus> open(const std::string& name) { return open_or_die(options(name)); }

  const std::string& first() const { return names_[0]; }
  const std::string& second() const { return names_[1]; }

  std::vector<std::string> names_;
};

std::vector<CanFrame> assorted_frames() {
  std::vector<CanFrame> frames;
  for (std::uint8_t dlc = 0; dlc <= 8; ++dlc) {
    std::vector<std::uint8_t> data;
    for (std::uint8_t i = 0; i < dlc; ++i)
      data.push_back(static_cast<std::uint8_t>(0x10 * i + dlc));
    frames.push_back(make_frame(0x600 + dlc, data).value());
  }
  frames.push_back(make_frame(0x000, {0x01, 0x00}).value());
  frames.push_back(make_frame(0x7FF, {0xFF}).value());
  frames.push_back(make_frame(0x1FFFFFFF, {0xCA, 0xFE}, IdFormat::kExtended).value());
  frames.push_back(make_frame(0x00000001, {}, IdFormat::kExtended).value());
  frames.push_back(make_remote_frame(0x701, 0).value());
  frames.push_back(make_remote_frame(0x702, 8).value());
  frames.push_back(make_remote_frame(0x18DAF100, 3, IdFormat::kExtended).value());
  return frames;
}

TEST_F(Vcan, TwoSocketsExchangeFramesInOrder) {
  auto a = open(first());
  auto b = open(first());
  EXPECT_EQ(a->kind(), BusKind::kSocketCan);
  EXPECT_EQ(a->state(), BusState::kErrorActive);
  const auto frames = assorted_frames();
  for (const CanFrame& frame : frames) ASSERT_TRUE(a->send(frame).ok());
  for (const CanFrame& expected : frames) {
    Received received = b->receive(kGenerous);
    ASSERT_NE(received.frame(), nullptr) << "waiting for " << to_string(expected);
    EXPECT_EQ(*received.frame(), expected);
    EXPECT_GT(received.stamp, 0);  // the kernel's receive timestamp
  }
  // Without CAN_RAW_RECV_OWN_MSGS a socket never gets its own frames: b's answer comes first.
  ASSERT_TRUE(b->send(marker()).ok());
  auto got = next_frame(*a);
  ASSERT_TRUE(got.has_value());
  EXPECT_EQ(*got, marker());
  EXPECT_EQ(a->stats().frames_sent, frames.size());
  EXPECT_EQ(b->stats().frames_received, frames.size());
}

// SocketCAN has no batch of its own: send_batch() writes the frames one by one, in order, and
// refuses a batch with an invalid frame before writing any.
TEST_F(Vcan, ABatchIsSentFrameByFrameInOrder) {
  auto a = open(first());
  auto b = open(first());
  const auto frames = assorted_frames();
  ASSERT_TRUE(a->send_batch(frames).ok());
  for (const CanFrame& expected : frames) {
    auto got = next_frame(*b);
    ASSERT_TRUE(got.has_value()) << "waiting for " << to_string(expected);
    EXPECT_EQ(*got, expected);
  }
  std::vector<CanFrame> invalid = {marker(1), marker(2)};
  invalid[1].id = 0x800;  // beyond 11 bits
  EXPECT_FALSE(a->send_batch(invalid).ok());
  ASSERT_TRUE(a->send(marker(3)).ok());
  EXPECT_EQ(next_frame(*b), marker(3));
  EXPECT_EQ(a->stats().frames_sent, frames.size() + 1);
}

TEST_F(Vcan, InterfacesAreSeparateBuses) {
  auto on_first = open(first());
  auto on_second_a = open(second());
  auto on_second_b = open(second());
  ASSERT_TRUE(on_first->send(make_frame(0x123, {1}).value()).ok());
  ASSERT_TRUE(on_second_a->send(marker()).ok());
  auto got = next_frame(*on_second_b);
  ASSERT_TRUE(got.has_value());
  EXPECT_EQ(*got, marker());
}

TEST_F(Vcan, ReceiveTimesOut) {
  auto bus = open(first());
  EXPECT_TRUE(bus->receive(0ms).timed_out());
  const auto start = std::chrono::steady_clock::now();
  EXPECT_TRUE(bus->receive(30ms).timed_out());
  EXPECT_GE(std::chrono::steady_clock::now() - start, 30ms);
}

// The kernel's filtering (CAN_RAW_FILTER) and the user-space rule the UDP bus applies
// (matches_any) select exactly the same frames.
TEST_F(Vcan, KernelFiltersAgreeWithTheUserSpaceRule) {
  CanFilter range;  // 0x180..0x1FF, standard only
  range.id = 0x180;
  range.mask = 0x780;
  range.format = FilterFormat::kStandard;
  CanFilter any_format;  // low byte 0x42 in either format
  any_format.id = 0x42;
  any_format.mask = 0xFF;
  CanFilter high_bits;  // extended ids with bits 24..28 = 0x18, any format
  high_bits.id = 0x18000000;
  high_bits.mask = 0x1F000000;
  CanFilter extended_range;
  extended_range.id = 0x00ABC000;
  extended_range.mask = 0x1FFFF000;
  extended_range.format = FilterFormat::kExtended;
  const std::vector<std::vector<CanFilter>> filter_sets = {
      {range, CanFilter::exact(0x701), CanFilter::exact(marker().id)},
      {any_format, high_bits, extended_range, CanFilter::exact(marker().id)},
      {CanFilter::exact(0x42, IdFormat::kExtended), CanFilter::exact(marker().id)},
  };

  std::mt19937 random(12345);
  std::vector<CanFrame> frames;
  for (int i = 0; i < 400; ++i) {
    const bool extended = random() % 2 == 0;
    std::uint32_t id = extended ? random() & kMaxExtendedId : random() & kMaxStandardId;
    // Bias towards identifiers near the filters so that many frames match.
    if (i % 4 == 0) id = (extended ? 0x18ABC000 : 0x180) | (random() & 0x7F);
    if (i % 4 == 1) id = (id & ~0xFFU) | 0x42;
    if (i % 8 == 2) id = 0x42;
    if (!extended && id == marker().id) id = 0x7FD;
    const IdFormat format = extended ? IdFormat::kExtended : IdFormat::kStandard;
    frames.push_back(i % 7 == 0
                         ? make_remote_frame(id, static_cast<std::uint8_t>(i % 9), format).value()
                         : make_frame(id, {static_cast<std::uint8_t>(i)}, format).value());
  }

  auto a = open(first());
  auto b = open(first());
  for (std::size_t set = 0; set < filter_sets.size(); ++set) {
    ASSERT_TRUE(b->set_filters(filter_sets[set]).ok());
    std::vector<CanFrame> expected;
    for (const CanFrame& frame : frames) {
      ASSERT_TRUE(a->send(frame).ok());
      if (matches_any(filter_sets[set], frame)) expected.push_back(frame);
    }
    ASSERT_TRUE(a->send(marker(static_cast<std::uint8_t>(set))).ok());
    expected.push_back(marker(static_cast<std::uint8_t>(set)));
    EXPECT_GT(expected.size(), 20U);  // the set really lets something through
    EXPECT_LT(expected.size(), frames.size());
    for (const CanFrame& want : expected) {
      auto got = next_frame(*b);
      ASSERT_TRUE(got.has_value()) << "set " << set << ": missing " << to_string(want);
      ASSERT_EQ(*got, want) << "set " << set;
    }
  }

  // An empty list receives no frames at all.
  ASSERT_TRUE(b->set_filters({}).ok());
  ASSERT_TRUE(a->send(marker(9)).ok());
  const std::vector<CanFilter> only_marker = {CanFilter::exact(marker().id)};
  EXPECT_TRUE(b->receive(50ms).timed_out());
  ASSERT_TRUE(b->set_filters(only_marker).ok());
  ASSERT_TRUE(a->send(marker(10)).ok());
  auto got = next_frame(*b);
  ASSERT_TRUE(got.has_value());
  EXPECT_EQ(*got, marker(10));
}

TEST_F(Vcan, ErrorFramesBecomeEventsAndStateChanges) {
  auto bus = open(first());
  // Error frames are delivered whatever the data-frame filters say.
  ASSERT_TRUE(bus->set_filters({}).ok());
  RawSocket raw(first());
  ASSERT_TRUE(raw.ok());

  struct Case {
    std::uint32_t classes;
    std::array<std::uint8_t, 8> data;
    std::vector<EventKind> kinds;
    BusState state_after;
  };
  std::array<std::uint8_t, 8> warning{};
  warning[1] = CAN_ERR_CRTL_TX_WARNING;
  std::array<std::uint8_t, 8> passive{};
  passive[1] = CAN_ERR_CRTL_TX_PASSIVE;
  std::array<std::uint8_t, 8> bus_error{};
  bus_error[2] = CAN_ERR_PROT_BIT0;
  bus_error[6] = 200;
  bus_error[7] = 5;
  const std::vector<Case> cases = {
      {CAN_ERR_CRTL, warning, {EventKind::kErrorWarning}, BusState::kErrorWarning},
      {CAN_ERR_CRTL | CAN_ERR_PROT | CAN_ERR_BUSERROR | CAN_ERR_CNT,
       [&] {
         auto d = bus_error;
         d[1] = CAN_ERR_CRTL_TX_PASSIVE;
         return d;
       }(),
       {EventKind::kErrorPassive, EventKind::kProtocolViolation, EventKind::kBusError},
       BusState::kErrorPassive},
      {CAN_ERR_ACK, {}, {EventKind::kNoAck}, BusState::kErrorPassive},
      {CAN_ERR_TX_TIMEOUT, {}, {EventKind::kTxTimeout}, BusState::kErrorPassive},
      {CAN_ERR_BUSOFF, {}, {EventKind::kBusOff}, BusState::kBusOff},
      {CAN_ERR_RESTARTED, {}, {EventKind::kRestarted}, BusState::kErrorActive},
      {CAN_ERR_CRTL, passive, {EventKind::kErrorPassive}, BusState::kErrorPassive},
      {CAN_ERR_LOSTARB, {}, {EventKind::kArbitrationLost}, BusState::kErrorPassive},
  };
  std::size_t event_count = 0;
  for (const Case& c : cases) {
    ASSERT_TRUE(raw.send_error(c.classes, c.data));
    for (EventKind kind : c.kinds) {
      auto event = next_event(*bus);
      ASSERT_TRUE(event.has_value()) << "waiting for " << to_string(kind);
      EXPECT_EQ(event->kind, kind) << describe(*event);
      EXPECT_EQ(event->error_classes, c.classes);
      EXPECT_EQ(event->state, c.state_after) << describe(*event);
      if ((c.classes & CAN_ERR_CNT) != 0) {
        EXPECT_EQ(event->tx_error_count, 200);
        EXPECT_EQ(event->rx_error_count, 5);
      }
      ++event_count;
    }
    EXPECT_EQ(bus->state(), c.state_after);
  }
  EXPECT_EQ(bus->stats().error_frames, cases.size());
  EXPECT_EQ(bus->stats().frames_received, 0U);  // error frames are never frames
}

TEST_F(Vcan, LogMatchesCandumpLineForLine) {
  const std::string candump = find_program("candump");
  const std::string stdbuf = find_program("stdbuf");
  ASSERT_FALSE(candump.empty()) << "candump not found: install can-utils (./react setup)";
  ASSERT_FALSE(stdbuf.empty());
  const auto log_path = std::filesystem::temp_directory_path() /
                        ("react_vcan_log_" + std::to_string(::getpid()) + ".log");
  BusOptions logged = options(first());
  logged.log_file = log_path.string();
  auto b = open_or_die(logged);
  auto a = open(first());
  RawSocket raw(first());
  ASSERT_TRUE(raw.ok());

  // candump with every error class enabled, line-buffered so each frame shows up at once.
  react::test::ChildProcess dump({stdbuf, "-oL", candump, "-L", first() + ",#1FFFFFFF"}, {});
  // Wait until candump listens: send a sync frame until it prints one.
  const CanFrame sync = make_frame(0x7FD, {}).value();
  bool listening = false;
  for (auto deadline = std::chrono::steady_clock::now() + kGenerous;
       !listening && std::chrono::steady_clock::now() < deadline;) {
    ASSERT_TRUE(a->send(sync).ok());
    listening = dump.read_line(200ms).has_value();
  }
  ASSERT_TRUE(listening) << "candump printed nothing";

  const auto frames = assorted_frames();
  for (const CanFrame& frame : frames) ASSERT_TRUE(a->send(frame).ok());
  std::array<std::uint8_t, 8> data{};
  data[1] = CAN_ERR_CRTL_RX_WARNING;
  ASSERT_TRUE(raw.send_error(CAN_ERR_CRTL, data));
  ASSERT_TRUE(a->send(marker()).ok());
  // b logs what it receives: read up to the marker.
  while (true) {
    auto got = next_frame(*b);
    ASSERT_TRUE(got.has_value());
    if (*got == marker()) break;
  }
  EXPECT_EQ(b->stats().log_dropped, 0U);
  b.reset();  // the log's writer thread writes everything queued when the bus closes

  auto without_sync = [&](std::vector<std::string> lines) {
    std::erase_if(lines,
                  [](const std::string& line) { return line.find(" 7FD#") != std::string::npos; });
    return lines;
  };
  std::vector<std::string> expected;
  std::ifstream log(log_path);
  for (std::string line; std::getline(log, line);) expected.push_back(line);
  expected = without_sync(expected);
  ASSERT_EQ(expected.size(), frames.size() + 2);  // frames, error frame, marker

  std::vector<std::string> printed;
  while (printed.size() < expected.size()) {
    auto line = dump.read_line(kGenerous);
    ASSERT_TRUE(line.has_value()) << "candump stopped after " << printed.size() << " lines";
    if (line->find(" 7FD#") == std::string::npos) printed.push_back(*line);
  }
  for (std::size_t i = 0; i < expected.size(); ++i) {
    // Both take the kernel's receive timestamp of the same frame, so even the stamps agree.
    EXPECT_EQ(printed[i], expected[i]) << "line " << i;
    if (i < frames.size()) {
      auto record = parse_candump(printed[i]);
      ASSERT_TRUE(record.ok()) << record.error().message;
      EXPECT_EQ(record->frame, frames[i]);
    }
  }
  std::filesystem::remove(log_path);
}

TEST_F(Vcan, InterfaceDownIsReportedAndTheBusResumesAfterUp) {
  auto a = open(first());
  auto b = open(first());
  ASSERT_TRUE(a->send(make_frame(0x100, {1}).value()).ok());
  ASSERT_TRUE(next_frame(*b).has_value());

  ASSERT_EQ(shell("ip link set dev " + first() + " down"), 0);
  auto down = next_event(*a);
  ASSERT_TRUE(down.has_value());
  EXPECT_EQ(down->kind, EventKind::kInterfaceDown);
  EXPECT_EQ(down->state, BusState::kDown);
  EXPECT_EQ(a->state(), BusState::kDown);
  auto sent = a->send(make_frame(0x100, {2}).value());
  ASSERT_FALSE(sent.ok());
  EXPECT_EQ(sent.error().code, ErrorCode::kInterfaceDown) << sent.error().message;
  // While down, receive() waits as asked and reports nothing new.
  EXPECT_TRUE(a->receive(50ms).timed_out());

  ASSERT_EQ(shell("ip link set dev " + first() + " up"), 0);
  auto up = next_event(*a);
  ASSERT_TRUE(up.has_value());
  EXPECT_EQ(up->kind, EventKind::kInterfaceUp);
  EXPECT_EQ(a->state(), BusState::kErrorActive);
  // b was idle through all of it: it hears about the down and the up on its next receive.
  std::vector<BusEvent> b_events;
  ASSERT_TRUE(a->send(marker()).ok());
  auto got = next_frame(*b, kGenerous, &b_events);
  ASSERT_TRUE(got.has_value());
  EXPECT_EQ(*got, marker());
  ASSERT_EQ(b_events.size(), 2U);
  EXPECT_EQ(b_events[0].kind, EventKind::kInterfaceDown);
  EXPECT_EQ(b_events[1].kind, EventKind::kInterfaceUp);
  // And the other way round, with no further event on either side.
  ASSERT_TRUE(b->send(marker(1)).ok());
  std::vector<BusEvent> a_events;
  got = next_frame(*a, kGenerous, &a_events);
  ASSERT_TRUE(got.has_value());
  EXPECT_EQ(*got, marker(1));
  EXPECT_TRUE(a_events.empty()) << describe(a_events.front());
  EXPECT_EQ(b->state(), BusState::kErrorActive);
}

TEST_F(Vcan, InterfaceRecreatedIsReconnectedWithItsFilters) {
  BusOptions filtered = options(second());
  filtered.filters = {CanFilter::exact(0x100), CanFilter::exact(marker().id)};
  auto a = open(second());
  auto b = open_or_die(filtered);

  ASSERT_EQ(shell("ip link del dev " + second()), 0);
  auto down = next_event(*b);
  ASSERT_TRUE(down.has_value());
  EXPECT_EQ(down->kind, EventKind::kInterfaceDown);
  EXPECT_TRUE(b->receive(50ms).timed_out());  // gone: nothing to reconnect to yet
  auto sent = a->send(make_frame(0x100, {1}).value());
  ASSERT_FALSE(sent.ok());
  EXPECT_EQ(sent.error().code, ErrorCode::kInterfaceDown) << sent.error().message;

  ASSERT_EQ(
      shell("ip link add dev " + second() + " type vcan && ip link set dev " + second() + " up"),
      0);
  auto up = next_event(*b);
  ASSERT_TRUE(up.has_value());
  EXPECT_EQ(up->kind, EventKind::kInterfaceUp);
  auto a_up = next_event(*a);
  ASSERT_TRUE(a_up.has_value());
  EXPECT_EQ(a_up->kind, EventKind::kInterfaceDown);
  a_up = next_event(*a);
  ASSERT_TRUE(a_up.has_value());
  EXPECT_EQ(a_up->kind, EventKind::kInterfaceUp);

  // Both sockets are bound to the new interface, and b's filters came along.
  auto fresh = open(second());
  ASSERT_TRUE(a->send(make_frame(0x200, {2}).value()).ok());
  ASSERT_TRUE(a->send(make_frame(0x100, {3}).value()).ok());
  ASSERT_TRUE(a->send(marker()).ok());
  auto got = next_frame(*b);
  ASSERT_TRUE(got.has_value());
  EXPECT_EQ(*got, make_frame(0x100, {3}).value());
  got = next_frame(*b);
  ASSERT_TRUE(got.has_value());
  EXPECT_EQ(*got, marker());
  got = next_frame(*fresh);
  ASSERT_TRUE(got.has_value());
  EXPECT_EQ(*got, make_frame(0x200, {2}).value());
  ASSERT_TRUE(b->send(marker(1)).ok());
  got = next_frame(*a);
  ASSERT_TRUE(got.has_value());
  EXPECT_EQ(*got, marker(1));
}

TEST_F(Vcan, OpeningADownInterfaceReportsItAndWaits) {
  ASSERT_EQ(shell("ip link set dev " + second() + " down"), 0);
  auto bus = open(second());
  EXPECT_EQ(bus->state(), BusState::kDown);
  auto down = next_event(*bus, 1s);
  ASSERT_TRUE(down.has_value());
  EXPECT_EQ(down->kind, EventKind::kInterfaceDown);
  ASSERT_EQ(shell("ip link set dev " + second() + " up"), 0);
  auto up = next_event(*bus);
  ASSERT_TRUE(up.has_value());
  EXPECT_EQ(up->kind, EventKind::kInterfaceUp);
  auto other = open(second());
  ASSERT_TRUE(other->send(marker()).ok());
  std::vector<BusEvent> later;
  auto got = next_frame(*bus, kGenerous, &later);
  ASSERT_TRUE(got.has_value());
  EXPECT_EQ(*got, marker());
  // The error the kernel left from binding to a down interface is not a second outage.
  EXPECT_TRUE(later.empty()) << describe(later.front());
  EXPECT_EQ(bus->state(), BusState::kErrorActive);
}

TEST_F(Vcan, FullReceiveQueueReportsDroppedFrames) {
  BusOptions small = options(first());
  small.receive_buffer_bytes = 1;  // rounded up to the kernel's minimum: a few frames
  auto a = open(first());
  auto b = open_or_die(small);
  std::uint64_t sent_ok = 0;
  // Far more than the tiny buffer holds, far less than the kernel's per-CPU backlog
  // (net.core.netdev_max_backlog, 1000), whose losses no socket counter sees.
  for (int i = 0; i < 300; ++i) {
    auto sent = a->send(make_frame(0x100, {static_cast<std::uint8_t>(i)}).value());
    if (sent.ok()) {
      ++sent_ok;
    } else {
      ASSERT_EQ(sent.error().code, ErrorCode::kBufferFull) << sent.error().message;
      std::this_thread::yield();
    }
  }
  std::vector<BusEvent> events;
  std::uint64_t frames = 0;
  for (Received r = b->receive(0ms); !r.timed_out(); r = b->receive(0ms)) {
    if (r.frame() != nullptr) ++frames;
    if (r.event() != nullptr) events.push_back(*r.event());
  }
  // The flood may still be draining from the kernel's backlog into the tiny buffer, which then
  // drops the marker like any frame: it is sent again every 200 ms until one arrives.
  std::uint64_t markers = 0;
  bool arrived = false;
  const auto deadline = std::chrono::steady_clock::now() + kGenerous;
  while (!arrived && std::chrono::steady_clock::now() < deadline) {
    ASSERT_TRUE(a->send(marker()).ok());
    ++markers;
    for (auto got = next_frame(*b, 200ms, &events); got; got = next_frame(*b, 200ms, &events)) {
      if (*got == marker()) {
        arrived = true;
        break;
      }
      ++frames;
    }
  }
  ASSERT_TRUE(arrived);
  std::uint64_t dropped = 0;
  for (const BusEvent& event : events) {
    EXPECT_EQ(event.kind, EventKind::kFramesDropped);
    dropped += event.dropped;
  }
  EXPECT_GT(dropped, 0U);
  EXPECT_EQ(b->stats().dropped, dropped);
  // <=: on a loaded machine the backlog may still lose a few, which only the kernel counts; the
  // drops may include markers but the one that arrived.
  EXPECT_LE(frames + dropped, sent_ok + markers - 1);
  EXPECT_GT(frames, 0U);
}

TEST_F(Vcan, WakeEndsAReceiveWithoutDeadline) {
  auto a = open(first());
  auto b = open(first());
  Watchdog watchdog("receive(nanoseconds::max()) on SocketCAN");
  const Received received = receive_without_deadline_ends_by_frame_then_wake(*a, *b);
  EXPECT_TRUE(received.timed_out());
  EXPECT_FALSE(b->receive(0ms).woken);  // taken
  // Also while the interface is down, where receive() polls the interface flags.
  ASSERT_EQ(shell("ip link set dev " + first() + " down"), 0);
  auto down = next_event(*b);
  ASSERT_TRUE(down.has_value());
  EXPECT_EQ(down->kind, EventKind::kInterfaceDown);
  b->wake();
  EXPECT_TRUE(b->receive(std::chrono::nanoseconds::max()).woken);
  ASSERT_EQ(shell("ip link set dev " + first() + " up"), 0);
  auto up = next_event(*b);
  ASSERT_TRUE(up.has_value());
  EXPECT_EQ(up->kind, EventKind::kInterfaceUp);
}

// The log file blocks (a full FIFO nobody reads, like an SD card stuck in writeback): send()
// and receive() go on, the lines that do not fit are dropped and counted.
TEST_F(Vcan, ABlockedLogNeverBlocksSendOrReceive) {
  StuckFifo fifo(
      (std::filesystem::temp_directory_path() / ("react_vcan_fifo_" + std::to_string(::getpid())))
          .string());
  ASSERT_TRUE(fifo.ok()) << "mkfifo: " << std::strerror(errno);
  BusOptions logged = options(first());
  logged.log_file = fifo.path();
  logged.log_options.queue_capacity = 32;
  auto a = open_or_die(logged);
  auto b = open(first());
  constexpr int kFrames = 200;
  {
    Watchdog watchdog("SocketCAN send()/receive() with a blocked log");
    for (int i = 0; i < kFrames; ++i) {
      const CanFrame frame = make_frame(0x200, {static_cast<std::uint8_t>(i)}).value();
      while (!b->send(frame).ok()) std::this_thread::yield();
      auto got = next_frame(*a);  // a logs each one it receives
      ASSERT_TRUE(got.has_value());
      EXPECT_EQ(*got, frame);
      while (!a->send(frame).ok()) std::this_thread::yield();  // and each one it sends
    }
  }
  const std::uint64_t dropped = a->stats().log_dropped;
  EXPECT_GE(dropped, 2U * kFrames - 2 * logged.log_options.queue_capacity);
  std::string data;
  std::thread reader([&] { data = fifo.drain(); });
  a.reset();
  reader.join();
  const auto lines = complete_lines(data);
  EXPECT_EQ(lines.size() + dropped, 2U * kFrames);
  for (const std::string& line : lines) {
    auto record = parse_candump(line);
    ASSERT_TRUE(record.ok()) << line << ": " << record.error().message;
  }
}

TEST_F(Vcan, InjectingErrorFramesIsForSimulatedBusesOnly) {
  auto bus = open(first());
  auto injected = bus->inject_error(bus_off_frame());
  ASSERT_FALSE(injected.ok());
  EXPECT_EQ(injected.error().code, ErrorCode::kUnsupported);
}

TEST_F(Vcan, OpenErrorsNameTheInterface) {
  BusOptions missing = options("vcan9");
  auto opened = open_bus(missing);
  ASSERT_FALSE(opened.ok());
  EXPECT_EQ(opened.error().code, ErrorCode::kNoSuchInterface);
  EXPECT_NE(opened.error().message.find("'vcan9' does not exist"), std::string::npos)
      << opened.error().message;

  auto loopback = open_bus(options("lo"));
  ASSERT_FALSE(loopback.ok());
  EXPECT_EQ(loopback.error().code, ErrorCode::kInvalidArgument);
  EXPECT_NE(loopback.error().message.find("not a CAN interface"), std::string::npos)
      << loopback.error().message;

  auto too_long = open_bus(options("vcan0123456789ab"));
  ASSERT_FALSE(too_long.ok());
  EXPECT_EQ(too_long.error().code, ErrorCode::kInvalidArgument);

  BusOptions bad_filter = options(first());
  bad_filter.filters = {CanFilter::exact(0x800)};
  EXPECT_FALSE(open_bus(bad_filter).ok());
}

TEST_F(Vcan, SendRejectsInvalidFrames) {
  auto bus = open(first());
  CanFrame frame;
  frame.id = 0x1;
  frame.dlc = 9;
  auto sent = bus->send(frame);
  ASSERT_FALSE(sent.ok());
  EXPECT_EQ(sent.error().code, ErrorCode::kInvalidArgument);
  EXPECT_EQ(bus->stats().send_errors, 1U);
}

}  // namespace
}  // namespace react::can
