// The UDP bus between two real processes: this test and react_can_udp_peer, which echoes
// frames back with a changed identifier. Sequenced on the peer's "ready" line and on frames,
// never on sleeps.

#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>

#include "child_process.hpp"
#include "react/can/bus.hpp"
#include "react/can/udp_wire.hpp"
#include "test_util.hpp"

namespace react::can {
namespace {

using namespace test;
using react::test::ChildProcess;

const std::string kPeer = REACT_CAN_UDP_PEER;

CanFrame echo_of(CanFrame frame) {
  frame.id |= frame.extended() ? 0x10000000U : 0x400U;
  return frame;
}

const CanFrame kQuit = make_frame(0x7FF, {}).value();

// The peer's final "received N malformed M" line (its log lines, if any, come before it).
std::string result_line(ChildProcess& peer) {
  while (auto line = peer.read_line(kGenerous)) {
    if (line->rfind("received ", 0) == 0) return *line;
  }
  return "(no result line)";
}

TEST(UdpBusProcesses, FramesGoBothWaysInOrder) {
  const std::string name = unique_bus_name("mp-echo");
  ChildProcess peer({kPeer, "--bus", name}, {});
  ASSERT_TRUE(peer.wait_for_line("ready", kGenerous));
  auto bus = open_or_die(udp_options(name));

  std::vector<CanFrame> sent;
  for (std::uint32_t i = 0; i < 100; ++i) {
    const std::uint8_t byte = static_cast<std::uint8_t>(i);
    std::vector<std::uint8_t> data(i % 9, byte);
    sent.push_back(make_frame(0x100 + i, data).value());
  }
  sent.push_back(make_frame(0x0ABCDEF, {1, 2, 3}, IdFormat::kExtended).value());
  sent.push_back(make_remote_frame(0x123, 4).value());
  for (const CanFrame& frame : sent) ASSERT_TRUE(bus->send(frame).ok());
  for (const CanFrame& frame : sent) {
    auto got = next_frame(*bus);
    ASSERT_TRUE(got.has_value()) << "no echo of " << to_string(frame);
    EXPECT_EQ(*got, echo_of(frame));
  }
  ASSERT_TRUE(bus->send(kQuit).ok());
  EXPECT_EQ(result_line(peer), "received " + std::to_string(sent.size()) + " malformed 0");
  EXPECT_EQ(peer.wait(kGenerous), 0);
}

TEST(UdpBusProcesses, FiltersApplyInTheOtherProcess) {
  const std::string name = unique_bus_name("mp-filter");
  // The peer only hears 0x180..0x1FF (TPDO1 of every node).
  ChildProcess peer({kPeer, "--bus", name, "--filter", "180:780"}, {});
  ASSERT_TRUE(peer.wait_for_line("ready", kGenerous));
  auto bus = open_or_die(udp_options(name));

  std::vector<CanFrame> expected;
  for (std::uint32_t id : {0x181U, 0x200U, 0x1FFU, 0x17FU, 0x185U, 0x080U}) {
    const CanFrame frame = make_frame(id, {0x01}).value();
    ASSERT_TRUE(bus->send(frame).ok());
    if (id >= 0x180 && id <= 0x1FF) expected.push_back(echo_of(frame));
  }
  for (const CanFrame& want : expected) {
    auto got = next_frame(*bus);
    ASSERT_TRUE(got.has_value());
    EXPECT_EQ(*got, want);
  }
  ASSERT_TRUE(bus->send(kQuit).ok());
  EXPECT_EQ(result_line(peer), "received 3 malformed 0");
  EXPECT_EQ(peer.wait(kGenerous), 0);
}

TEST(UdpBusProcesses, PeerSurvivesMalformedDatagrams) {
  const std::string name = unique_bus_name("mp-garbage");
  ChildProcess peer({kPeer, "--bus", name}, {});
  ASSERT_TRUE(peer.wait_for_line("ready", kGenerous));
  auto bus = open_or_die(udp_options(name));

  const int raw = ::socket(AF_INET, SOCK_DGRAM, 0);
  ASSERT_GE(raw, 0);
  int yes = 1;
  ::setsockopt(raw, SOL_SOCKET, SO_BROADCAST, &yes, sizeof yes);
  sockaddr_in to{};
  to.sin_family = AF_INET;
  to.sin_port = htons(default_udp_port(name));
  ::inet_pton(AF_INET, "127.255.255.255", &to.sin_addr);
  std::vector<std::vector<std::uint8_t>> garbage = {{},
                                                    {'R', 'C', 'A', 'N'},
                                                    std::vector<std::uint8_t>(kDatagramSize, 0xFF),
                                                    std::vector<std::uint8_t>(5000, 0x00)};
  for (const auto& bytes : garbage) {
    ASSERT_EQ(
        ::sendto(raw, bytes.data(), bytes.size(), 0, reinterpret_cast<sockaddr*>(&to), sizeof to),
        static_cast<ssize_t>(bytes.size()));
  }
  ::close(raw);

  const CanFrame frame = make_frame(0x222, {0xAA}).value();
  ASSERT_TRUE(bus->send(frame).ok());
  auto got = next_frame(*bus);
  ASSERT_TRUE(got.has_value());
  EXPECT_EQ(*got, echo_of(frame));
  // The garbage went out a whole round trip before the quit frame.
  ASSERT_TRUE(bus->send(kQuit).ok());
  EXPECT_EQ(result_line(peer), "received 1 malformed " + std::to_string(garbage.size()));
  EXPECT_EQ(peer.wait(kGenerous), 0);
  // This process saw the garbage as well and went on too.
  EXPECT_EQ(bus->stats().frames_received, 1U);
}

TEST(UdpBusProcesses, ThreeParticipantsAcrossTwoProcesses) {
  const std::string name = unique_bus_name("mp-three");
  ChildProcess peer({kPeer, "--bus", name}, {});
  ASSERT_TRUE(peer.wait_for_line("ready", kGenerous));
  auto a = open_or_die(udp_options(name));
  auto b = open_or_die(udp_options(name));
  const CanFrame frame = make_frame(0x010, {0x01}).value();
  ASSERT_TRUE(a->send(frame).ok());
  // b sees a's frame and the peer's echo; a sees only the echo.
  auto b_first = next_frame(*b);
  auto b_second = next_frame(*b);
  ASSERT_TRUE(b_first && b_second);
  EXPECT_EQ(*b_first, frame);
  EXPECT_EQ(*b_second, echo_of(frame));
  auto a_first = next_frame(*a);
  ASSERT_TRUE(a_first);
  EXPECT_EQ(*a_first, echo_of(frame));
  ASSERT_TRUE(b->send(kQuit).ok());
  // The peer also echoed nothing of b's until the quit; a receives the quit frame from b.
  auto a_second = next_frame(*a);
  ASSERT_TRUE(a_second);
  EXPECT_EQ(*a_second, kQuit);
  EXPECT_EQ(result_line(peer), "received 1 malformed 0");
  EXPECT_EQ(peer.wait(kGenerous), 0);
}

}  // namespace
}  // namespace react::can
