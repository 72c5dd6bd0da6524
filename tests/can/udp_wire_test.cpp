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
  datagram.frames = {make_frame(0x601, {0x40, 0x41, 0x60, 0x00}).value()};
  return datagram;
}

std::vector<std::uint8_t> encoded(const Datagram& datagram) {
  const EncodedDatagram bytes = encode_datagram(datagram);
  const auto view = bytes.view();
  return {view.begin(), view.end()};
}

using Bytes = std::vector<std::uint8_t>;
using BadCases = std::vector<std::pair<std::string, Bytes>>;

// `good` with byte `index` set to `value`.
Bytes with_byte(const Bytes& good, std::size_t index, std::uint8_t value) {
  Bytes bytes = good;
  bytes[index] = value;
  return bytes;
}

void expect_rejected(const BadCases& bad) {
  for (const auto& [what, bytes] : bad) {
    auto decoded = decode_datagram(bytes);
    EXPECT_FALSE(decoded.ok()) << "accepted: " << what;
    if (!decoded.ok()) {
      EXPECT_EQ(decoded.error().code, ErrorCode::kInvalidArgument) << what;
    }
  }
}

// Decodes every datagram that differs from `good` in one byte (all 256 values in every
// position) and hands those that decode to `check`: none may crash the decoder.
template <class Check>
void for_each_one_byte_change(const Bytes& good, Check check) {
  for (std::size_t index = 0; index < good.size(); ++index) {
    for (int value = 0; value < 256; ++value) {
      auto decoded = decode_datagram(with_byte(good, index, static_cast<std::uint8_t>(value)));
      if (decoded.ok()) check(decoded.value());
    }
  }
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
    datagram.frames = {frame};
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
  auto with = [&](std::size_t index, std::uint8_t value) { return with_byte(good, index, value); };
  BadCases bad = {
      {"empty", {}},
      {"short", std::vector<std::uint8_t>(good.begin(), good.end() - 1)},
      {"magic", with(0, 'X')},
      {"version 3", with(4, 3)},
      {"version 2 of this size", with(4, 2)},
      {"flags", with(5, 0x04)},
      {"reserved", with(7, 1)},
      {"dlc 9", with(6, 9)},
      {"dlc 255", with(6, 255)},
      {"standard id 0x800", with(26, 0x08)},
      {"id flag bits", with(24, 0x80)},
      {"padding past the dlc", with(35, 0x55)},
  };
  auto remote = sample();
  remote.frames = {make_remote_frame(0x601, 4).value()};
  auto remote_with_data = encoded(remote);
  remote_with_data[28] = 1;
  bad.emplace_back("remote frame with data", remote_with_data);
  auto longer = good;
  longer.push_back(0);
  bad.emplace_back("long", longer);

  expect_rejected(bad);
}

// Every single-byte corruption either decodes to a valid frame or is rejected; none crashes.
TEST(UdpWire, SurvivesEveryByteValueInEveryPosition) {
  for_each_one_byte_change(encoded(sample()), [](const Datagram& decoded) {
    ASSERT_EQ(decoded.frames.size(), 1U);
    EXPECT_TRUE(validate(decoded.frames[0]).ok());
  });
}

Datagram error_sample() {
  Datagram datagram = sample();
  datagram.frames.clear();
  ErrorFrame error;
  error.classes = 0x004 | 0x200;  // CAN_ERR_CRTL | CAN_ERR_CNT
  error.data[1] = 0x20;           // CAN_ERR_CRTL_TX_PASSIVE
  error.data[6] = 130;
  error.data[7] = 4;
  datagram.error = error;
  return datagram;
}

TEST(UdpWire, CarriesErrorFramesAsSocketCanDoes) {
  const Datagram datagram = error_sample();
  const auto bytes = encoded(datagram);
  EXPECT_EQ(bytes[5], 0x04);   // the error flag alone
  EXPECT_EQ(bytes[6], 8);      // CAN_ERR_DLC
  EXPECT_EQ(bytes[26], 0x02);  // error classes 0x00000204 in the identifier
  EXPECT_EQ(bytes[27], 0x04);
  EXPECT_EQ(bytes[29], 0x20);  // data[1]
  EXPECT_EQ(bytes[34], 130);   // data[6]
  auto decoded = decode_datagram(bytes);
  ASSERT_TRUE(decoded.ok()) << decoded.error().message;
  EXPECT_EQ(decoded.value(), datagram);
  ASSERT_TRUE(decoded->error.has_value());
  const auto events = decode_error_frame(*decoded->error, BusState::kErrorActive, 0);
  ASSERT_EQ(events.size(), 1U);
  EXPECT_EQ(events[0].kind, EventKind::kErrorPassive);
  EXPECT_EQ(events[0].tx_error_count, 130);

  // Every error class the kernel defines, and unknown ones, up to the largest identifier.
  for (std::uint32_t classes : {0x001U, 0x040U, 0x100U, 0x3FFU, 0x1FFFFFFFU}) {
    Datagram other = error_sample();
    other.error->classes = classes;
    auto round = decode_datagram(encoded(other));
    ASSERT_TRUE(round.ok()) << classes << ": " << round.error().message;
    EXPECT_EQ(round.value(), other);
  }
  // Data frames decode without an error frame.
  auto data = decode_datagram(encoded(sample()));
  ASSERT_TRUE(data.ok());
  EXPECT_FALSE(data->error.has_value());
}

TEST(UdpWire, RejectsMalformedErrorFrames) {
  const auto good = encoded(error_sample());
  ASSERT_TRUE(decode_datagram(good).ok());
  auto with = [&](std::size_t index, std::uint8_t value) { return with_byte(good, index, value); };
  auto with_classes = [&](std::uint32_t classes) {
    auto bytes = good;
    for (int i = 0; i < 4; ++i)
      bytes[24 + static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(classes >> (24 - 8 * i));
    return bytes;
  };
  const BadCases bad = {
      {"error + extended", with(5, 0x05)},
      {"error + remote", with(5, 0x06)},
      {"error + unknown flag", with(5, 0x0C)},
      {"dlc 0", with(6, 0)},
      {"dlc 7", with(6, 7)},
      {"dlc 9", with(6, 9)},
      {"no error class", with_classes(0)},
      {"CAN_ERR_FLAG in the identifier", with_classes(0x20000004U)},
      {"CAN_EFF_FLAG in the identifier", with_classes(0x80000004U)},
      {"reserved", with(7, 1)},
  };
  expect_rejected(bad);
  ErrorFrame zero;
  EXPECT_FALSE(validate_error_frame(zero).ok());
  zero.classes = 0x40;
  EXPECT_TRUE(validate_error_frame(zero).ok());
}

// The same for an error datagram: every single-byte corruption decodes to something valid or
// is rejected.
TEST(UdpWire, ErrorDatagramsSurviveEveryByteValueInEveryPosition) {
  for_each_one_byte_change(encoded(error_sample()), [](const Datagram& decoded) {
    if (decoded.error) {
      EXPECT_TRUE(validate_error_frame(*decoded.error).ok());
    } else {
      EXPECT_TRUE(validate_batch(decoded.frames.frames()).ok());
    }
  });
}

Datagram batch_sample() {
  Datagram datagram = sample();
  datagram.frames = {
      make_frame(0x77F, {0x05}).value(),                                // heartbeat
      make_frame(0x201, {0x0F, 0x00, 0x10, 0x27, 0x00, 0x00}).value(),  // RPDO1 node 1
      make_frame(0x202, {0x0F, 0x00, 0xF0, 0xD8, 0xFF, 0xFF}).value(),  // RPDO1 node 2
      make_remote_frame(0x12345, 8, IdFormat::kExtended).value(),
      make_frame(0x1FFFFFFF, {1, 2, 3, 4, 5, 6, 7, 8}, IdFormat::kExtended).value(),
  };
  return datagram;
}

TEST(UdpWire, ABatchOfFramesIsOneVersion2Datagram) {
  const Datagram datagram = batch_sample();
  const auto bytes = encoded(datagram);
  ASSERT_EQ(bytes.size(), kBatchHeaderSize + 5 * kBatchRecordSize);
  EXPECT_EQ(bytes[0], 'R');
  EXPECT_EQ(bytes[4], kBatchDatagramVersion);
  EXPECT_EQ(bytes[5], 5);      // frame count
  EXPECT_EQ(bytes[16], 0x01);  // sender at the offset of version 1 (the echo filter's)
  EXPECT_EQ(bytes[24], 0x00);  // record 0: flags
  EXPECT_EQ(bytes[25], 1);     //   DLC
  EXPECT_EQ(bytes[30], 0x07);  //   identifier 0x0000077F
  EXPECT_EQ(bytes[31], 0x7F);
  EXPECT_EQ(bytes[32], 0x05);           //   data
  EXPECT_EQ(bytes[24 + 3 * 16], 0x03);  // record 3: extended | remote
  auto decoded = decode_datagram(bytes);
  ASSERT_TRUE(decoded.ok()) << decoded.error().message;
  EXPECT_EQ(decoded.value(), datagram);

  // Every count from 2 to the capacity; one frame stays version 1.
  for (std::size_t count = 1; count <= FrameBatch::kCapacity; ++count) {
    Datagram sized = sample();
    sized.frames.clear();
    for (std::size_t i = 0; i < count; ++i) {
      sized.frames.push_back(
          make_frame(static_cast<std::uint32_t>(0x180 + i), {static_cast<std::uint8_t>(i)})
              .value());
    }
    const auto sized_bytes = encoded(sized);
    EXPECT_EQ(sized_bytes.size(),
              count == 1 ? kDatagramSize : kBatchHeaderSize + count * kBatchRecordSize);
    auto round = decode_datagram(sized_bytes);
    ASSERT_TRUE(round.ok()) << count << ": " << round.error().message;
    EXPECT_EQ(round.value(), sized);
  }
}

TEST(UdpWire, RejectsMalformedBatches) {
  const auto good = encoded(batch_sample());
  ASSERT_TRUE(decode_datagram(good).ok());
  auto with = [&](std::size_t index, std::uint8_t value) { return with_byte(good, index, value); };
  auto longer = good;
  longer.push_back(0);
  const std::size_t record2 = kBatchHeaderSize + 2 * kBatchRecordSize;
  const BadCases bad = {
      {"count 0", with(5, 0)},
      {"count 1", with(5, 1)},
      {"count 4 for 5 records", with(5, 4)},
      {"count 6 for 5 records", with(5, 6)},
      {"count 17", with(5, 17)},
      {"reserved 6", with(6, 1)},
      {"reserved 7", with(7, 1)},
      {"short", std::vector<std::uint8_t>(good.begin(), good.end() - 1)},
      {"long", longer},
      {"only a header", std::vector<std::uint8_t>(good.begin(), good.begin() + 24)},
      {"record flags: error", with(record2, 0x04)},
      {"record flags: unknown", with(record2, 0x80)},
      {"record reserved", with(record2 + 2, 1)},
      {"record dlc 9", with(record2 + 1, 9)},
      {"record standard id 0x800", with(record2 + 6, 0x08)},
      {"record padding past the dlc", with(record2 + 15, 0x55)},
  };
  expect_rejected(bad);
  // The error names the record.
  auto named = decode_datagram(with(record2 + 1, 9));
  ASSERT_FALSE(named.ok());
  EXPECT_NE(named.error().message.find("frame 2 of the batch"), std::string::npos)
      << named.error().message;
}

// Every single-byte corruption of a batch decodes to valid frames or is rejected.
TEST(UdpWire, BatchesSurviveEveryByteValueInEveryPosition) {
  for_each_one_byte_change(encoded(batch_sample()), [](const Datagram& decoded) {
    EXPECT_FALSE(decoded.error.has_value());
    EXPECT_EQ(decoded.frames.size(), 5U);
    EXPECT_TRUE(validate_batch(decoded.frames.frames()).ok());
  });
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
