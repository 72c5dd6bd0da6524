// The UDP bus datagram: round trip and rejection of everything malformed.

#include "react/can/udp_wire.hpp"

#include <gtest/gtest.h>

#include <vector>

#include "react/can/bus.hpp"

namespace react::can {
namespace {

Datagram sample() {
  Datagram datagram;
  datagram.bus_hash = bus_hash("robot1");
  datagram.sender = 0x0123456789ABCDEFULL;
  datagram.frame = make_frame(0x601, {0x40, 0x41, 0x60, 0x00}).value();
  return datagram;
}

std::vector<std::uint8_t> encoded(const Datagram& datagram) {
  const auto bytes = encode_datagram(datagram);
  return {bytes.begin(), bytes.end()};
}

TEST(UdpWire, RoundTripsEveryKindOfFrame) {
  std::vector<CanFrame> frames = {
      make_frame(0x601, {0x40, 0x41, 0x60, 0x00}).value(),
      make_frame(0x000, {}).value(),
      make_frame(0x7FF, {1, 2, 3, 4, 5, 6, 7, 8}).value(),
      make_frame(0x1FFFFFFF, {0xFF}, IdFormat::kExtended).value(),
      make_remote_frame(0x701, 1).value(),
      make_remote_frame(0x12345, 8, IdFormat::kExtended).value(),
  };
  for (const CanFrame& frame : frames) {
    Datagram datagram = sample();
    datagram.frame = frame;
    const auto bytes = encoded(datagram);
    ASSERT_EQ(bytes.size(), kDatagramSize);
    auto decoded = decode_datagram(bytes);
    ASSERT_TRUE(decoded.ok()) << to_string(frame) << ": " << decoded.error().message;
    EXPECT_EQ(decoded.value(), datagram);
  }
}

TEST(UdpWire, LayoutIsNetworkByteOrder) {
  const auto bytes = encoded(sample());
  EXPECT_EQ(bytes[0], 'R');
  EXPECT_EQ(bytes[3], 'N');
  EXPECT_EQ(bytes[4], kDatagramVersion);
  EXPECT_EQ(bytes[6], 4);      // DLC
  EXPECT_EQ(bytes[16], 0x01);  // sender, most significant byte first
  EXPECT_EQ(bytes[26], 0x06);  // identifier 0x00000601
  EXPECT_EQ(bytes[27], 0x01);
  EXPECT_EQ(bytes[28], 0x40);  // data
}

TEST(UdpWire, RejectsMalformedDatagrams) {
  const auto good = encoded(sample());
  ASSERT_TRUE(decode_datagram(good).ok());
  auto with = [&](std::size_t index, std::uint8_t value) {
    auto bytes = good;
    bytes[index] = value;
    return bytes;
  };
  std::vector<std::pair<std::string, std::vector<std::uint8_t>>> bad = {
      {"empty", {}},
      {"short", std::vector<std::uint8_t>(good.begin(), good.end() - 1)},
      {"magic", with(0, 'X')},
      {"version", with(4, 2)},
      {"flags", with(5, 0x04)},
      {"reserved", with(7, 1)},
      {"dlc 9", with(6, 9)},
      {"dlc 255", with(6, 255)},
      {"standard id 0x800", with(26, 0x08)},
      {"id flag bits", with(24, 0x80)},
      {"padding past the dlc", with(35, 0x55)},
  };
  auto remote = sample();
  remote.frame = make_remote_frame(0x601, 4).value();
  auto remote_with_data = encoded(remote);
  remote_with_data[28] = 1;
  bad.emplace_back("remote frame with data", remote_with_data);
  auto longer = good;
  longer.push_back(0);
  bad.emplace_back("long", longer);

  for (const auto& [what, bytes] : bad) {
    auto decoded = decode_datagram(bytes);
    EXPECT_FALSE(decoded.ok()) << "accepted: " << what;
    if (!decoded.ok()) {
      EXPECT_EQ(decoded.error().code, ErrorCode::kInvalidArgument) << what;
    }
  }
}

// Every single-byte corruption either decodes to a valid frame or is rejected; none crashes.
TEST(UdpWire, SurvivesEveryByteValueInEveryPosition) {
  const auto good = encoded(sample());
  for (std::size_t index = 0; index < good.size(); ++index) {
    for (int value = 0; value < 256; ++value) {
      auto bytes = good;
      bytes[index] = static_cast<std::uint8_t>(value);
      auto decoded = decode_datagram(bytes);
      if (decoded.ok()) {
        EXPECT_TRUE(validate(decoded->frame).ok());
      }
    }
  }
}

TEST(UdpWire, BusHashIsFnv1a64) {
  EXPECT_EQ(bus_hash(""), 0xcbf29ce484222325ULL);
  EXPECT_EQ(bus_hash("a"), 0xaf63dc4c8601ec8cULL);
  EXPECT_NE(bus_hash("robot1"), bus_hash("robot2"));
}

TEST(UdpWire, DefaultPortsStayInTheirRange) {
  for (const char* name : {"a", "robot1", "robot2", "vcan0", "a-much-longer-bus-name"}) {
    const std::uint16_t port = default_udp_port(name);
    EXPECT_GE(port, kUdpPortBase);
    EXPECT_LT(port, kUdpPortBase + kUdpPortCount);
  }
  EXPECT_EQ(default_udp_port("robot1"), default_udp_port("robot1"));
}

}  // namespace
}  // namespace react::can
