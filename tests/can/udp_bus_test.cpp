// The user-space UDP bus between bus objects of one process: delivery to every other
// participant and not to the sender, order, filters, timeouts, malformed input, logging.

#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>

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
  good.frame = make_frame(0x123, {1, 2}).value();
  const auto good_bytes = encode_datagram(good);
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

TEST(UdpBus, FullReceiveQueueReportsDroppedFrames) {
  const std::string name = unique_bus_name("overflow");
  BusOptions small = udp_options(name);
  small.receive_buffer_bytes = 1;  // the kernel rounds it up to its minimum (a few frames)
  auto a = open_or_die(udp_options(name));
  auto b = open_or_die(small);
  constexpr int kFrames = 2000;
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
  EXPECT_EQ(static_cast<std::uint64_t>(frames) + dropped, sent_ok);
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

  std::ifstream file(path);
  std::vector<CandumpRecord> records;
  for (std::string line; std::getline(file, line);) {
    auto record = parse_candump(line);
    ASSERT_TRUE(record.ok()) << line << ": " << record.error().message;
    records.push_back(record.value());
  }
  ASSERT_EQ(records.size(), 2U);
  EXPECT_EQ(records[0].frame, out);
  EXPECT_EQ(records[1].frame, in);
  EXPECT_EQ(records[0].interface, name);
  EXPECT_GT(records[0].stamp, 0);
  a.reset();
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

}  // namespace
}  // namespace react::can
