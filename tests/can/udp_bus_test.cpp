// The user-space UDP bus between bus objects of one process: delivery to every other
// participant and not to the sender, order, filters, timeouts, wake(), injected error frames,
// malformed input, logging (also into a file that blocks).

#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <thread>

#include "react/can/bus.hpp"
#include "react/can/candump.hpp"
#include "react/can/udp_wire.hpp"
#include "test_util.hpp"

namespace react::can {
namespace {

using namespace test;

std::vector<CanFrame> assorted_frames() {
  std::vector<CanFrame> frames;
  for (std::uint8_t dlc = 0; dlc <= 8; ++dlc) {
    std::vector<std::uint8_t> data;
    for (std::uint8_t i = 0; i < dlc; ++i)
      data.push_back(static_cast<std::uint8_t>(0x11 * i + dlc));
    frames.push_back(make_frame(0x100 + dlc, data).value());
  }
  frames.push_back(make_frame(0x1ABCDEF0, {0xCA, 0xFE}, IdFormat::kExtended).value());
  frames.push_back(make_frame(0x000, {0x01, 0x00}).value());  // NMT start all
  frames.push_back(make_remote_frame(0x701, 1).value());
  frames.push_back(make_remote_frame(0x18FEF100, 8, IdFormat::kExtended).value());
  return frames;
}

TEST(UdpBus, OtherParticipantReceivesEveryFrameInOrder) {
  const std::string name = unique_bus_name("order");
  auto a = open_or_die(udp_options(name));
  auto b = open_or_die(udp_options(name));
  EXPECT_EQ(a->kind(), BusKind::kUdp);
  EXPECT_EQ(a->interface(), name);
  EXPECT_EQ(a->state(), BusState::kErrorActive);

  const auto frames = assorted_frames();
  for (const CanFrame& frame : frames) ASSERT_TRUE(a->send(frame).ok());
  for (const CanFrame& expected : frames) {
    auto got = next_frame(*b);
    ASSERT_TRUE(got.has_value()) << "missing " << to_string(expected);
    EXPECT_EQ(*got, expected);
  }
  EXPECT_EQ(a->stats().frames_sent, frames.size());
  EXPECT_EQ(b->stats().frames_received, frames.size());
}

TEST(UdpBus, SenderDoesNotReceiveItsOwnFrames) {
  const std::string name = unique_bus_name("own");
  auto a = open_or_die(udp_options(name));
  auto b = open_or_die(udp_options(name));
  for (int i = 0; i < 5; ++i) ASSERT_TRUE(a->send(make_frame(0x200, {1}).value()).ok());
  ASSERT_TRUE(next_frame(*b).has_value());
  // b answers with a marker; had a seen its own frames, they would come before it.
  ASSERT_TRUE(b->send(marker()).ok());
  auto first = next_frame(*a);
  ASSERT_TRUE(first.has_value());
  EXPECT_EQ(*first, marker());
  // They never reached a's queue: the kernel's echo filter dropped them (read back, they would
  // have come before the marker and been counted here).
  EXPECT_EQ(a->stats().looped_back, 0U);
  EXPECT_EQ(b->stats().looped_back, 0U);
}

TEST(UdpBus, EveryParticipantSeesEveryOtherParticipant) {
  const std::string name = unique_bus_name("three");
  std::vector<std::unique_ptr<CanBus>> buses;
  for (int i = 0; i < 3; ++i) buses.push_back(open_or_die(udp_options(name)));
  for (std::size_t sender = 0; sender < buses.size(); ++sender) {
    const CanFrame frame = make_frame(0x300 + static_cast<std::uint32_t>(sender), {0x42}).value();
    ASSERT_TRUE(buses[sender]->send(frame).ok());
    for (std::size_t receiver = 0; receiver < buses.size(); ++receiver) {
      if (receiver == sender) continue;
      auto got = next_frame(*buses[receiver]);
      ASSERT_TRUE(got.has_value()) << sender << " -> " << receiver;
      EXPECT_EQ(*got, frame);
    }
  }
}

TEST(UdpBus, BusesWithDifferentNamesOnOnePortStayApart) {
  BusOptions x = udp_options(unique_bus_name("x"));
  BusOptions y = udp_options(unique_bus_name("y"));
  x.udp.port = default_udp_port(x.interface);
  y.udp.port = x.udp.port;  // forced onto one port
  auto x1 = open_or_die(x);
  auto x2 = open_or_die(x);
  auto y1 = open_or_die(y);
  ASSERT_TRUE(y1->send(make_frame(0x111, {1}).value()).ok());
  ASSERT_TRUE(x1->send(marker()).ok());
  auto got = next_frame(*x2);
  ASSERT_TRUE(got.has_value());
  EXPECT_EQ(*got, marker());  // y's frame never showed up
  // The foreign datagram is counted, not delivered (it may be counted just after the marker).
  const auto deadline = std::chrono::steady_clock::now() + kGenerous;
  while (x2->stats().foreign < 1 && std::chrono::steady_clock::now() < deadline) {
    x2->receive(10ms);
  }
  EXPECT_EQ(x2->stats().foreign, 1U);
}

TEST(UdpBus, MulticastGroupOnLoopback) {
  BusOptions options = udp_options(unique_bus_name("mcast"));
  options.udp.address = "239.255.42.99";
  auto a = open_bus(options);
  ASSERT_TRUE(a.ok()) << a.error().message;
  auto b = open_or_die(options);
  auto c = open_or_die(options);
  const CanFrame first = make_frame(0x321, {9, 8, 7}).value();
  ASSERT_TRUE(a.value()->send(first).ok());
  ASSERT_TRUE(a.value()->send(marker()).ok());
  for (CanBus* receiver : {b.get(), c.get()}) {
    auto got = next_frame(*receiver);
    ASSERT_TRUE(got.has_value());
    EXPECT_EQ(*got, first);
    got = next_frame(*receiver);  // exactly once: no duplicate before the marker
    ASSERT_TRUE(got.has_value());
    EXPECT_EQ(*got, marker());
  }
}

TEST(UdpBus, FiltersSelectWhatIsReceived) {
  const std::string name = unique_bus_name("filters");
  BusOptions filtered = udp_options(name);
  CanFilter tpdo1;
  tpdo1.id = 0x180;
  tpdo1.mask = 0x780;
  tpdo1.format = FilterFormat::kStandard;
  filtered.filters = {tpdo1, CanFilter::exact(0x1ABCDEF0, IdFormat::kExtended),
                      CanFilter::exact(marker().id)};
  auto a = open_or_die(udp_options(name));
  auto b = open_or_die(filtered);

  std::vector<CanFrame> sent = {
      make_frame(0x181, {1}).value(),
      make_frame(0x201, {2}).value(),
      make_frame(0x1FF, {3}).value(),
      make_frame(0x17F, {4}).value(),
      make_frame(0x181, {5}, IdFormat::kExtended).value(),
      make_frame(0x1ABCDEF0, {6}, IdFormat::kExtended).value(),
      make_frame(0x1ABCDEF1, {7}, IdFormat::kExtended).value(),
      make_remote_frame(0x185, 0).value(),
  };
  std::vector<CanFrame> expected;
  for (const CanFrame& frame : sent) {
    ASSERT_TRUE(a->send(frame).ok());
    if (matches_any(filtered.filters, frame)) expected.push_back(frame);
  }
  ASSERT_EQ(expected.size(), 4U);  // 0x181, 0x1FF, 0x1ABCDEF0 (ext), 0x185 (remote)
  ASSERT_TRUE(a->send(marker()).ok());
  expected.push_back(marker());
  for (const CanFrame& want : expected) {
    auto got = next_frame(*b);
    ASSERT_TRUE(got.has_value());
    EXPECT_EQ(*got, want);
  }
  EXPECT_EQ(b->stats().filtered, sent.size() - 4);

  // Replacing the filters at run time; an empty list receives nothing at all.
  ASSERT_TRUE(b->set_filters({}).ok());
  ASSERT_TRUE(a->send(marker(1)).ok());
  const std::vector<CanFilter> only_marker = {CanFilter::exact(marker().id)};
  // The empty list is in force until the next set_filters: wait until marker(1) was filtered.
  const auto deadline = std::chrono::steady_clock::now() + kGenerous;
  while (b->stats().filtered < sent.size() - 3 && std::chrono::steady_clock::now() < deadline) {
    EXPECT_TRUE(b->receive(10ms).timed_out());
  }
  ASSERT_EQ(b->stats().filtered, sent.size() - 3);
  ASSERT_TRUE(b->set_filters(only_marker).ok());
  ASSERT_TRUE(a->send(make_frame(0x181, {1}).value()).ok());
  ASSERT_TRUE(a->send(marker(2)).ok());
  auto got = next_frame(*b);
  ASSERT_TRUE(got.has_value());
  EXPECT_EQ(*got, marker(2));

  std::vector<CanFilter> invalid = {CanFilter::exact(0x800)};
  invalid[0].format = FilterFormat::kStandard;
  EXPECT_FALSE(b->set_filters(invalid).ok());
}

TEST(UdpBus, ReceiveTimesOutWhenNothingComes) {
  auto bus = open_or_die(udp_options(unique_bus_name("timeout")));
  EXPECT_TRUE(bus->receive(0ms).timed_out());
  const auto start = std::chrono::steady_clock::now();
  EXPECT_TRUE(bus->receive(30ms).timed_out());
  // It waits at least as long as asked (an upper bound would be a speed test).
  EXPECT_GE(std::chrono::steady_clock::now() - start, 30ms);
  EXPECT_TRUE(bus->receive(-5ms).timed_out());  // negative: just look
}

TEST(UdpBus, ReceiveReturnsAsSoonAsAFrameArrives) {
  const std::string name = unique_bus_name("wake");
  auto a = open_or_die(udp_options(name));
  auto b = open_or_die(udp_options(name));
  std::thread sender([&] {
    std::this_thread::sleep_for(20ms);
    EXPECT_TRUE(a->send(make_frame(0x55, {1}).value()).ok());
  });
  // The timeout is far longer than the test: getting the frame proves receive() woke for it.
  Received received = b->receive(kGenerous);
  sender.join();
  ASSERT_NE(received.frame(), nullptr);
  EXPECT_EQ(*received.frame(), make_frame(0x55, {1}).value());
  EXPECT_GT(received.stamp, 0);
}

int raw_udp_socket() { return ::socket(AF_INET, SOCK_DGRAM, 0); }

void send_raw(int fd, const std::string& address, std::uint16_t port,
              const std::vector<std::uint8_t>& bytes) {
  sockaddr_in to{};
  to.sin_family = AF_INET;
  to.sin_port = htons(port);
  ::inet_pton(AF_INET, address.c_str(), &to.sin_addr);
  int yes = 1;
  ::setsockopt(fd, SOL_SOCKET, SO_BROADCAST, &yes, sizeof yes);
  ASSERT_EQ(
      ::sendto(fd, bytes.data(), bytes.size(), 0, reinterpret_cast<sockaddr*>(&to), sizeof to),
      static_cast<ssize_t>(bytes.size()));
}

TEST(UdpBus, MalformedDatagramsAreCountedAndSkipped) {
  const std::string name = unique_bus_name("malformed");
  auto a = open_or_die(udp_options(name));
  auto b = open_or_die(udp_options(name));
  const std::uint16_t port = default_udp_port(name);

  Datagram good;
  good.bus_hash = bus_hash(name);
  good.sender = 1;
  good.frames = {make_frame(0x123, {1, 2}).value()};
  const auto good_bytes = encode_datagram(good).view();
  std::vector<std::vector<std::uint8_t>> garbage = {
      {},
      {0x00},
      std::vector<std::uint8_t>(1000, 0xFF),
      std::vector<std::uint8_t>(good_bytes.begin(), good_bytes.end() - 1),
  };
  auto corrupt = [&](std::size_t index, std::uint8_t value) {
    std::vector<std::uint8_t> bytes(good_bytes.begin(), good_bytes.end());
    bytes[index] = value;
    garbage.push_back(bytes);
  };
  corrupt(0, 'X');    // magic
  corrupt(4, 99);     // version
  corrupt(6, 12);     // DLC
  corrupt(26, 0x08);  // standard identifier 0x801
  corrupt(4, 2);      // version 2 (a batch) of a version 1 size

  const int raw = raw_udp_socket();
  ASSERT_GE(raw, 0);
  for (const auto& bytes : garbage) send_raw(raw, "127.255.255.255", port, bytes);
  ::close(raw);
  ASSERT_TRUE(a->send(marker()).ok());

  auto got = next_frame(*b);
  ASSERT_TRUE(got.has_value());
  EXPECT_EQ(*got, marker());
  // The garbage came from another socket, so it may be read just after the marker.
  const auto deadline = std::chrono::steady_clock::now() + kGenerous;
  while (b->stats().malformed < garbage.size() && std::chrono::steady_clock::now() < deadline) {
    EXPECT_TRUE(b->receive(10ms).timed_out());
  }
  EXPECT_EQ(b->stats().malformed, garbage.size());
  EXPECT_EQ(b->stats().frames_received, 1U);
  // The bus works on.
  ASSERT_TRUE(a->send(marker(1)).ok());
  got = next_frame(*b);
  ASSERT_TRUE(got.has_value());
  EXPECT_EQ(*got, marker(1));
}

// A socket on the bus's address and port that sees every datagram, as the bus objects do.
class DatagramCounter {
 public:
  explicit DatagramCounter(std::uint16_t port) : fd_(::socket(AF_INET, SOCK_DGRAM, 0)) {
    int yes = 1;
    ::setsockopt(fd_, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
    sockaddr_in address{};
    address.sin_family = AF_INET;
    address.sin_port = htons(port);
    ::inet_pton(AF_INET, "127.255.255.255", &address.sin_addr);
    bound_ = ::bind(fd_, reinterpret_cast<sockaddr*>(&address), sizeof address) == 0;
    timeval timeout{};
    timeout.tv_sec = std::chrono::duration_cast<std::chrono::seconds>(kGenerous).count();
    ::setsockopt(fd_, SOL_SOCKET, SO_RCVTIMEO, &timeout, sizeof timeout);
  }
  ~DatagramCounter() { ::close(fd_); }
  bool bound() const { return bound_; }
  // The next datagram's bytes (empty if none came within kGenerous).
  std::vector<std::uint8_t> next() {
    std::vector<std::uint8_t> bytes(kMaxDatagramSize + 1);
    const ssize_t size = ::recv(fd_, bytes.data(), bytes.size(), 0);
    bytes.resize(size > 0 ? static_cast<std::size_t>(size) : 0);
    return bytes;
  }

 private:
  int fd_;
  bool bound_ = false;
};

TEST(UdpBus, ABatchIsOneDatagramAndArrivesFrameByFrameInOrder) {
  const std::string name = unique_bus_name("batch");
  auto a = open_or_die(udp_options(name));
  auto b = open_or_die(udp_options(name));
  DatagramCounter wire(default_udp_port(name));
  ASSERT_TRUE(wire.bound());

  const auto frames = assorted_frames();  // 13 frames
  ASSERT_TRUE(a->send_batch(frames).ok());
  for (const CanFrame& expected : frames) {
    auto got = next_frame(*b);
    ASSERT_TRUE(got.has_value()) << "missing " << to_string(expected);
    EXPECT_EQ(*got, expected);
  }
  const auto datagram = wire.next();
  EXPECT_EQ(datagram.size(), kBatchHeaderSize + frames.size() * kBatchRecordSize);
  EXPECT_EQ(a->stats().frames_sent, frames.size());
  EXPECT_EQ(b->stats().frames_received, frames.size());

  // More than one datagram holds: 16 + 4, still in order; one frame alone is version 1.
  std::vector<CanFrame> many;
  for (std::uint8_t i = 0; i < 20; ++i) many.push_back(make_frame(0x180 + i, {i}).value());
  ASSERT_TRUE(a->send_batch(many).ok());
  ASSERT_TRUE(a->send_batch(std::span<const CanFrame>(&many[0], 1)).ok());
  for (const CanFrame& expected : many) EXPECT_EQ(next_frame(*b), expected);
  EXPECT_EQ(next_frame(*b), many[0]);
  EXPECT_EQ(wire.next().size(), kMaxDatagramSize);
  EXPECT_EQ(wire.next().size(), kBatchHeaderSize + 4 * kBatchRecordSize);
  EXPECT_EQ(wire.next().size(), kDatagramSize);
  // An empty batch sends nothing.
  EXPECT_TRUE(a->send_batch({}).ok());
  EXPECT_EQ(a->stats().frames_sent, frames.size() + many.size() + 1);
}

TEST(UdpBus, FiltersApplyToEachFrameOfABatch) {
  const std::string name = unique_bus_name("batch-filter");
  auto a = open_or_die(udp_options(name));
  auto b = open_or_die(udp_options(name));
  const CanFilter only_0x181 = CanFilter::exact(0x181);
  ASSERT_TRUE(b->set_filters(std::span<const CanFilter>(&only_0x181, 1)).ok());
  const std::vector<CanFrame> frames = {make_frame(0x180, {0}).value(),
                                        make_frame(0x181, {1}).value(),
                                        make_frame(0x182, {2}).value()};
  ASSERT_TRUE(a->send_batch(frames).ok());
  EXPECT_EQ(next_frame(*b), frames[1]);
  EXPECT_TRUE(b->receive(0ms).timed_out());
  EXPECT_EQ(b->stats().filtered, 2U);
  EXPECT_EQ(b->stats().frames_received, 1U);
}

TEST(UdpBus, ABatchWithAnInvalidFrameSendsNothing) {
  const std::string name = unique_bus_name("batch-invalid");
  auto a = open_or_die(udp_options(name));
  auto b = open_or_die(udp_options(name));
  std::vector<CanFrame> frames = {make_frame(0x180, {0}).value(), make_frame(0x181, {1}).value()};
  frames[1].dlc = 9;
  const auto sent = a->send_batch(frames);
  ASSERT_FALSE(sent.ok());
  EXPECT_EQ(sent.error().code, ErrorCode::kInvalidArgument);
  EXPECT_NE(sent.error().message.find("frame 1 of the batch"), std::string::npos)
      << sent.error().message;
  EXPECT_EQ(a->stats().send_errors, 2U);
  EXPECT_EQ(a->stats().frames_sent, 0U);
  // The first thing b receives is what comes next, not the batch's valid frame.
  ASSERT_TRUE(a->send(marker()).ok());
  EXPECT_EQ(next_frame(*b), marker());
}

TEST(UdpBus, FullReceiveQueueReportsDroppedFrames) {
  const std::string name = unique_bus_name("overflow");
  BusOptions small = udp_options(name);
  small.receive_buffer_bytes = 1;  // the kernel rounds it up to its minimum (a few frames)
  auto a = open_or_die(udp_options(name));
  auto b = open_or_die(small);
  // Far more than the tiny buffer holds, far less than the kernel's per-CPU backlog
  // (net.core.netdev_max_backlog, 1000), whose losses no socket counter sees.
  constexpr int kFrames = 300;
  std::uint64_t sent_ok = 0;
  for (int i = 0; i < kFrames; ++i) {
    auto sent = a->send(make_frame(0x100, {static_cast<std::uint8_t>(i)}).value());
    ASSERT_TRUE(sent.ok() || sent.error().code == ErrorCode::kBufferFull);
    if (sent.ok()) ++sent_ok;
  }
  // Read what fitted. The kernel stamps each queued datagram with the socket's drop count at
  // that moment, so the loss shows up with the first frame queued after it: the marker.
  std::vector<BusEvent> events;
  int frames = 0;
  for (Received r = b->receive(0ms); !r.timed_out(); r = b->receive(0ms)) {
    if (r.frame() != nullptr) ++frames;
    if (r.event() != nullptr) events.push_back(*r.event());
  }
  ASSERT_TRUE(a->send(marker()).ok());
  while (true) {
    auto got = next_frame(*b, kGenerous, &events);
    ASSERT_TRUE(got.has_value());
    if (*got == marker()) break;
    ++frames;
  }
  ASSERT_FALSE(events.empty());
  EXPECT_EQ(events.back().kind, EventKind::kFramesDropped);
  std::uint64_t dropped = 0;
  for (const BusEvent& event : events) dropped += event.dropped;
  EXPECT_GT(dropped, 0U);
  EXPECT_EQ(b->stats().dropped, dropped);
  // <=: on a loaded machine the backlog may still lose a few, which only the kernel counts.
  EXPECT_LE(static_cast<std::uint64_t>(frames) + dropped, sent_ok);
  EXPECT_GT(frames, 0);
}

// The kernel counts what the echo filter drops among a socket's lost datagrams (SO_RXQ_OVFL);
// the bus takes its own sends off, so that a busy sender does not report losses it never had.
TEST(UdpBus, OwnFramesDroppedByTheEchoFilterAreNotLosses) {
  const std::string name = unique_bus_name("echo");
  auto a = open_or_die(udp_options(name));
  auto b = open_or_die(udp_options(name));
  constexpr int kFrames = 200;
  for (int i = 0; i < kFrames; ++i) {
    ASSERT_TRUE(a->send(make_frame(0x180, {static_cast<std::uint8_t>(i)}).value()).ok());
    if (i % 20 == 19) {  // b keeps up with it, so b loses nothing either
      for (int k = 0; k < 20; ++k) ASSERT_TRUE(next_frame(*b).has_value());
    }
  }
  ASSERT_TRUE(b->send(marker()).ok());
  std::vector<BusEvent> events;
  auto got = next_frame(*a, kGenerous, &events);
  ASSERT_TRUE(got.has_value());
  EXPECT_EQ(*got, marker());
  EXPECT_TRUE(events.empty());
  EXPECT_EQ(a->stats().dropped, 0U);
  EXPECT_EQ(a->stats().looped_back, 0U);
  EXPECT_EQ(b->stats().dropped, 0U);
}

TEST(UdpBus, SendRejectsInvalidFrames) {
  auto bus = open_or_die(udp_options(unique_bus_name("invalid")));
  CanFrame frame;
  frame.id = 0x800;
  auto sent = bus->send(frame);
  ASSERT_FALSE(sent.ok());
  EXPECT_EQ(sent.error().code, ErrorCode::kInvalidArgument);
  frame.id = 1;
  frame.dlc = 9;
  EXPECT_FALSE(bus->send(frame).ok());
  EXPECT_EQ(bus->stats().send_errors, 2U);
  EXPECT_EQ(bus->stats().frames_sent, 0U);
}

TEST(UdpBus, OneThreadSendsWhileAnotherReceives) {
  const std::string name = unique_bus_name("threads");
  auto a = open_or_die(udp_options(name));
  auto b = open_or_die(udp_options(name));
  constexpr int kFrames = 200;
  std::thread b_sender([&] {
    for (int i = 0; i < kFrames; ++i) {
      while (!b->send(make_frame(0x400, {static_cast<std::uint8_t>(i)}).value()).ok()) {
        std::this_thread::yield();
      }
    }
  });
  std::thread a_sender([&] {
    for (int i = 0; i < kFrames; ++i) {
      while (!a->send(make_frame(0x500, {static_cast<std::uint8_t>(i)}).value()).ok()) {
        std::this_thread::yield();
      }
    }
  });
  int a_got = 0;
  int b_got = 0;
  for (int i = 0; i < kFrames; ++i) {
    auto frame = next_frame(*a);
    ASSERT_TRUE(frame.has_value());
    EXPECT_EQ(frame->id, 0x400U);
    EXPECT_EQ(frame->data[0], static_cast<std::uint8_t>(a_got++));
  }
  for (int i = 0; i < kFrames; ++i) {
    auto frame = next_frame(*b);
    ASSERT_TRUE(frame.has_value());
    EXPECT_EQ(frame->id, 0x500U);
    EXPECT_EQ(frame->data[0], static_cast<std::uint8_t>(b_got++));
  }
  a_sender.join();
  b_sender.join();
}

TEST(UdpBus, LogsSentAndReceivedFramesInCandumpFormat) {
  const std::string name = unique_bus_name("log");
  const auto path = std::filesystem::temp_directory_path() / (name + ".log");
  BusOptions logged = udp_options(name);
  logged.log_file = path.string();
  auto a = open_or_die(logged);
  auto b = open_or_die(udp_options(name));
  const CanFrame out = make_frame(0x601, {0x40, 0x41, 0x60, 0x00}).value();
  const CanFrame in = make_frame(0x581, {0x4B, 0x41, 0x60, 0x00, 0x37, 0x06}).value();
  ASSERT_TRUE(a->send(out).ok());
  ASSERT_TRUE(next_frame(*b).has_value());
  ASSERT_TRUE(b->send(in).ok());
  ASSERT_TRUE(next_frame(*a).has_value());
  // Error frames are logged too: the one a receives and the one it injects.
  ASSERT_TRUE(b->inject_error(bus_off_frame()).ok());
  ASSERT_TRUE(next_event(*a).has_value());
  ASSERT_TRUE(a->inject_error(restarted_frame()).ok());
  EXPECT_EQ(a->stats().log_dropped, 0U);
  // The log has a writer thread: closing the bus writes everything queued.
  a.reset();

  std::ifstream file(path);
  std::vector<std::string> lines;
  for (std::string line; std::getline(file, line);) lines.push_back(line);
  ASSERT_EQ(lines.size(), 4U);
  std::vector<CandumpRecord> records;
  for (std::size_t i = 0; i < 2; ++i) {
    auto record = parse_candump(lines[i]);
    ASSERT_TRUE(record.ok()) << lines[i] << ": " << record.error().message;
    records.push_back(record.value());
  }
  EXPECT_EQ(records[0].frame, out);
  EXPECT_EQ(records[1].frame, in);
  EXPECT_EQ(records[0].interface, name);
  EXPECT_GT(records[0].stamp, 0);
  auto ends_with = [](const std::string& line, const std::string& tail) {
    return line.size() >= tail.size() &&
           line.compare(line.size() - tail.size(), tail.size(), tail) == 0;
  };
  EXPECT_TRUE(ends_with(lines[2], ") " + name + " 20000040#0000000000000000")) << lines[2];
  EXPECT_TRUE(ends_with(lines[3], ") " + name + " 20000100#0000000000000000")) << lines[3];
  std::filesystem::remove(path);
}

TEST(UdpBus, OpenRejectsBadOptions) {
  BusOptions options = udp_options("");
  auto opened = open_bus(options);
  ASSERT_FALSE(opened.ok());
  EXPECT_EQ(opened.error().code, ErrorCode::kInvalidArgument);

  options.interface = std::string(65, 'x');
  opened = open_bus(options);
  ASSERT_FALSE(opened.ok());
  EXPECT_NE(opened.error().message.find("65 characters"), std::string::npos)
      << opened.error().message;

  options.interface = "has space";
  EXPECT_FALSE(open_bus(options).ok());

  options.interface = unique_bus_name("opts");
  options.udp.address = "not-an-address";
  opened = open_bus(options);
  ASSERT_FALSE(opened.ok());
  EXPECT_NE(opened.error().message.find("not-an-address"), std::string::npos);
  options.udp.address = "127.0.0.1";  // unicast: one receiver only, not a bus
  EXPECT_FALSE(open_bus(options).ok());
  options.udp.address = "127.255.255.255";

  CanFilter bad;
  bad.mask = 0xFFFFFFFF;
  options.filters = {CanFilter::all(), bad};
  opened = open_bus(options);
  ASSERT_FALSE(opened.ok());
  EXPECT_NE(opened.error().message.find("filters[1]"), std::string::npos);
  options.filters = {CanFilter::all()};

  options.log_file = "/nonexistent-dir/can.log";
  opened = open_bus(options);
  ASSERT_FALSE(opened.ok());
  EXPECT_EQ(opened.error().code, ErrorCode::kIo);
}

TEST(UdpBus, AddressesThatLeaveLoopbackNeedTheOptIn) {
  BusOptions options = udp_options(unique_bus_name("lan"));
  // A LAN's broadcast address would put the robot's motor frames on the LAN.
  for (const char* address : {"192.168.1.255", "10.255.255.255", "255.255.255.255"}) {
    options.udp.address = address;
    auto opened = open_bus(options);
    ASSERT_FALSE(opened.ok()) << address;
    EXPECT_EQ(opened.error().code, ErrorCode::kInvalidArgument) << address;
    EXPECT_NE(opened.error().message.find("allow_non_loopback"), std::string::npos)
        << opened.error().message;
  }
  // Inside 127/8 only 127.255.255.255 is a broadcast address: 127.0.0.255 would be unicast.
  options.udp.address = "127.0.0.255";
  auto unicast = open_bus(options);
  ASSERT_FALSE(unicast.ok());
  EXPECT_EQ(unicast.error().code, ErrorCode::kInvalidArgument);
  EXPECT_NE(unicast.error().message.find("127.255.255.255"), std::string::npos)
      << unicast.error().message;
  // With the opt-in the address check passes; what is left is whether this host has an
  // interface with that broadcast address (bind), which is the host's business.
  options.udp.allow_non_loopback = true;
  options.udp.address = "192.0.2.255";  // TEST-NET-1: no interface has it here
  auto opted_in = open_bus(options);
  if (!opted_in.ok()) {
    EXPECT_EQ(opted_in.error().code, ErrorCode::kIo) << opted_in.error().message;
  }
  options.udp.address = "127.0.0.1";  // unicast stays refused
  EXPECT_FALSE(open_bus(options).ok());
}

TEST(UdpBus, InjectedErrorFramesBecomeEventsAndStateOfTheOthers) {
  const std::string name = unique_bus_name("errors");
  auto simulator = open_or_die(udp_options(name));
  BusOptions quiet = udp_options(name);
  quiet.filters = {};  // error frames pass whatever the data filters say, as on SocketCAN
  auto driver = open_or_die(quiet);
  auto bystander = open_or_die(udp_options(name));
  EXPECT_EQ(driver->state(), BusState::kErrorActive);

  struct Case {
    ErrorFrame frame;
    EventKind kind;
    BusState state_after;
  };
  const std::vector<Case> cases = {
      {error_warning_frame(100, 0), EventKind::kErrorWarning, BusState::kErrorWarning},
      {error_passive_frame(130, 2), EventKind::kErrorPassive, BusState::kErrorPassive},
      {bus_off_frame(), EventKind::kBusOff, BusState::kBusOff},
      {restarted_frame(), EventKind::kRestarted, BusState::kErrorActive},
      {error_passive_frame(), EventKind::kErrorPassive, BusState::kErrorPassive},
      {error_active_frame(), EventKind::kErrorActive, BusState::kErrorActive},
  };
  for (const Case& c : cases) {
    ASSERT_TRUE(simulator->inject_error(c.frame).ok());
    for (CanBus* receiver : {driver.get(), bystander.get()}) {
      auto event = next_event(*receiver);
      ASSERT_TRUE(event.has_value()) << "waiting for " << to_string(c.kind);
      EXPECT_EQ(event->kind, c.kind) << describe(*event);
      EXPECT_EQ(event->state, c.state_after) << describe(*event);
      EXPECT_EQ(event->error_classes, c.frame.classes);
      EXPECT_EQ(event->error_data, c.frame.data);
      EXPECT_EQ(receiver->state(), c.state_after);
    }
  }
  // The counters travel in the data, as CAN_ERR_CNT frames carry them.
  ASSERT_TRUE(simulator->inject_error(error_passive_frame(200, 7)).ok());
  auto counted = next_event(*driver);
  ASSERT_TRUE(counted.has_value());
  EXPECT_EQ(counted->tx_error_count, 200);
  EXPECT_EQ(counted->rx_error_count, 7);
  EXPECT_EQ(describe(*counted), "error passive (tx errors 200, rx errors 7)");

  // The injecting bus itself sees nothing, like its own frames, and keeps its state.
  EXPECT_EQ(simulator->state(), BusState::kErrorActive);
  EXPECT_TRUE(simulator->receive(0ms).timed_out());
  EXPECT_EQ(driver->stats().error_frames, cases.size() + 1);
  EXPECT_EQ(driver->stats().frames_received, 0U);  // error frames are never frames
  EXPECT_EQ(simulator->stats().frames_sent, 0U);
}

TEST(UdpBus, ErrorEventsKeepTheirPlaceAmongTheFrames) {
  const std::string name = unique_bus_name("error-order");
  auto a = open_or_die(udp_options(name));
  auto b = open_or_die(udp_options(name));
  const CanFrame before = make_frame(0x181, {1}).value();
  ASSERT_TRUE(a->send(before).ok());
  ASSERT_TRUE(a->inject_error(bus_off_frame()).ok());
  ASSERT_TRUE(a->send(marker()).ok());
  Received first = b->receive(kGenerous);
  ASSERT_NE(first.frame(), nullptr);
  EXPECT_EQ(*first.frame(), before);
  EXPECT_EQ(b->state(), BusState::kErrorActive);  // not yet: the error frame comes next
  Received second = b->receive(kGenerous);
  ASSERT_NE(second.event(), nullptr);
  EXPECT_EQ(second.event()->kind, EventKind::kBusOff);
  EXPECT_GT(second.stamp, 0);
  Received third = b->receive(kGenerous);
  ASSERT_NE(third.frame(), nullptr);
  EXPECT_EQ(*third.frame(), marker());
}

TEST(UdpBus, InjectErrorRejectsFramesWithoutAValidClass) {
  auto bus = open_or_die(udp_options(unique_bus_name("bad-error")));
  ErrorFrame none;  // classes 0
  auto injected = bus->inject_error(none);
  ASSERT_FALSE(injected.ok());
  EXPECT_EQ(injected.error().code, ErrorCode::kInvalidArgument);
  ErrorFrame flagged;
  flagged.classes = 0x20000000U | 0x040U;  // with CAN_ERR_FLAG: not the bare classes
  EXPECT_FALSE(bus->inject_error(flagged).ok());
}

TEST(UdpBus, WakeEndsABlockedReceive) {
  auto bus = open_or_die(udp_options(unique_bus_name("wake-up")));
  std::thread waker([&] {
    std::this_thread::sleep_for(20ms);
    bus->wake();
  });
  // The timeout is far longer than the test: returning at all proves wake() ended the wait
  // (a wake() that came before the wait began is kept, so there is no race either way).
  Watchdog watchdog("receive() after wake()");
  Received received = bus->receive(kGenerous);
  waker.join();
  EXPECT_TRUE(received.woken);
  EXPECT_TRUE(received.timed_out());  // nothing received
  EXPECT_EQ(received.stamp, 0);
  // Taken: the next receive waits (and times out) again.
  Received next = bus->receive(0ms);
  EXPECT_TRUE(next.timed_out());
  EXPECT_FALSE(next.woken);
}

TEST(UdpBus, WakesBeforeTheWaitAreKeptAndCountAsOne) {
  const std::string name = unique_bus_name("wake-early");
  auto a = open_or_die(udp_options(name));
  auto b = open_or_die(udp_options(name));
  b->wake();
  b->wake();
  Received received = b->receive(kGenerous);
  EXPECT_TRUE(received.woken);
  EXPECT_FALSE(b->receive(0ms).woken);
  // Frames still come after a wake.
  ASSERT_TRUE(a->send(marker()).ok());
  auto got = next_frame(*b);
  ASSERT_TRUE(got.has_value());
  EXPECT_EQ(*got, marker());
}

TEST(UdpBus, UnboundedTimeoutWaitsForAFrameOrAWake) {
  const std::string name = unique_bus_name("forever");
  auto a = open_or_die(udp_options(name));
  auto b = open_or_die(udp_options(name));
  Watchdog watchdog("receive(nanoseconds::max())");
  receive_without_deadline_ends_by_frame_then_wake(*a, *b);
  // Other huge timeouts too.
  b->wake();
  EXPECT_TRUE(b->receive(std::chrono::hours(24 * 365 * 1000)).woken);
}

// The log file blocks (a FIFO nobody reads, like an SD card stuck in writeback): send() and
// receive() go on, the lines that do not fit are dropped and counted.
TEST(UdpBus, ABlockedLogNeverBlocksSendOrReceive) {
  const std::string name = unique_bus_name("stuck-log");
  StuckFifo fifo((std::filesystem::temp_directory_path() / (name + ".fifo")).string());
  ASSERT_TRUE(fifo.ok()) << "mkfifo: " << std::strerror(errno);
  BusOptions logged = udp_options(name);
  logged.log_file = fifo.path();
  logged.log_options.queue_capacity = 64;
  auto a = open_or_die(logged);
  auto b = open_or_die(udp_options(name));

  // 600 lines: far more than the writer's batch and the queue (64 each) hold.
  constexpr int kFrames = 300;
  {
    Watchdog watchdog("send()/receive() with a blocked log");
    for (int i = 0; i < kFrames; ++i) {
      const CanFrame frame = make_frame(0x200, {static_cast<std::uint8_t>(i)}).value();
      while (!b->send(frame).ok()) std::this_thread::yield();
    }
    for (int i = 0; i < kFrames; ++i) {  // a logs each one it receives
      auto got = next_frame(*a);
      ASSERT_TRUE(got.has_value());
      EXPECT_EQ(got->data[0], static_cast<std::uint8_t>(i));
    }
    for (int i = 0; i < kFrames; ++i) {  // and each one it sends
      const CanFrame frame = make_frame(0x300, {static_cast<std::uint8_t>(i)}).value();
      auto sent = a->send(frame);
      ASSERT_TRUE(sent.ok() || sent.error().code == ErrorCode::kBufferFull);
    }
  }
  const BusStats stats = a->stats();
  EXPECT_GE(stats.log_dropped, 2U * kFrames - 2 * logged.log_options.queue_capacity);
  EXPECT_EQ(stats.frames_received, static_cast<std::uint64_t>(kFrames));

  // Once the file takes data again the writer catches up; closing the bus writes the rest.
  std::string data;
  std::thread reader([&] { data = fifo.drain(); });
  const std::uint64_t dropped = a->stats().log_dropped;
  const std::uint64_t lines_logged = stats.frames_received + a->stats().frames_sent;
  a.reset();
  reader.join();
  const auto lines = complete_lines(data);
  EXPECT_EQ(lines.size() + dropped, lines_logged);
  ASSERT_FALSE(lines.empty());
  for (const std::string& line : lines) {
    auto record = parse_candump(line);
    ASSERT_TRUE(record.ok()) << line << ": " << record.error().message;
  }
  // Dropped lines are the newest: the log begins with the first frame received.
  EXPECT_EQ(parse_candump(lines.front()).value().frame, make_frame(0x200, {0}).value());
}

}  // namespace
}  // namespace react::can
