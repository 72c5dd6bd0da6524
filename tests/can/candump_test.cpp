// candump log format: exact lines, parsing back, the file logger.

#include "react/can/candump.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

namespace react::can {
namespace {

constexpr TimeNs kStamp = 1699999999'123456'789;  // ns; the log keeps microseconds

TEST(CandumpFormat, DataFrames) {
  EXPECT_EQ(format_candump(kStamp, "can0", make_frame(0x123, {0xDE, 0xAD, 0xBE, 0xEF}).value()),
            "(1699999999.123456) can0 123#DEADBEEF");
  EXPECT_EQ(format_candump(kStamp, "vcan0", make_frame(0x7FF, {}).value()),
            "(1699999999.123456) vcan0 7FF#");
  EXPECT_EQ(format_candump(kStamp, "can1",
                           make_frame(0x1ABCDEF0, {0x00, 0x0F}, IdFormat::kExtended).value()),
            "(1699999999.123456) can1 1ABCDEF0#000F");
}

TEST(CandumpFormat, RemoteFrames) {
  EXPECT_EQ(format_candump(kStamp, "can0", make_remote_frame(0x123, 0).value()),
            "(1699999999.123456) can0 123#R");
  EXPECT_EQ(format_candump(kStamp, "can0", make_remote_frame(0x123, 4).value()),
            "(1699999999.123456) can0 123#R4");
}

TEST(CandumpFormat, PadsSecondsAndMicroseconds) {
  EXPECT_EQ(format_candump(5'000'001'000, "can0", make_frame(0x1, {0x01}).value()),
            "(0000000005.000001) can0 001#01");
  EXPECT_EQ(format_candump(0, "can0", make_frame(0x1, {}).value()),
            "(0000000000.000000) can0 001#");
}

TEST(CandumpFormat, ErrorFrames) {
  std::array<std::uint8_t, 8> data{};
  data[1] = 0x04;
  EXPECT_EQ(format_candump_error(kStamp, "can0", 0x004, data),
            "(1699999999.123456) can0 20000004#0004000000000000");
}

TEST(CandumpParse, ReadsBackWhatItWrites) {
  const std::vector<CanFrame> frames = {
      make_frame(0x123, {0xDE, 0xAD, 0xBE, 0xEF}).value(),
      make_frame(0x000, {}).value(),
      make_frame(0x7FF, {1, 2, 3, 4, 5, 6, 7, 8}).value(),
      make_frame(0x1FFFFFFF, {0xAB}, IdFormat::kExtended).value(),
      make_frame(0x5, {}, IdFormat::kExtended).value(),
      make_remote_frame(0x701, 0).value(),
      make_remote_frame(0x701, 8).value(),
      make_remote_frame(0x18DA00F1, 3, IdFormat::kExtended).value(),
  };
  for (const CanFrame& frame : frames) {
    const std::string line = format_candump(kStamp, "robot1", frame);
    auto parsed = parse_candump(line + "\n");
    ASSERT_TRUE(parsed.ok()) << line << ": " << parsed.error().message;
    EXPECT_EQ(parsed->frame, frame) << line;
    EXPECT_EQ(parsed->interface, "robot1");
    EXPECT_EQ(parsed->stamp, 1699999999'123456'000);
  }
}

TEST(CandumpParse, AcceptsCandumpsLowerCaseAndDirectionSuffix) {
  auto parsed = parse_candump("(1699999999.000001) can0 1ab#deadbeef R");
  ASSERT_TRUE(parsed.ok()) << parsed.error().message;
  EXPECT_EQ(parsed->frame, make_frame(0x1AB, {0xDE, 0xAD, 0xBE, 0xEF}).value());
}

TEST(CandumpParse, RejectsMalformedLines) {
  const std::vector<std::string> bad = {
      "",
      "1699999999.123456 can0 123#00",                       // no parentheses
      "(1699999999) can0 123#00",                            // no microseconds
      "(1699999999.12345) can0 123#00",                      // 5 digits of microseconds
      "(16999x9999.123456) can0 123#00",                     // not a number
      "(1699999999.123456)can0 123#00",                      // no space
      "(1699999999.123456) can0",                            // no frame
      "(1699999999.123456) can0 12#00",                      // 2-digit identifier
      "(1699999999.123456) can0 800#00",                     // standard identifier too large
      "(1699999999.123456) can0 123#0",                      // odd digits
      "(1699999999.123456) can0 123#0G",                     // not hex
      "(1699999999.123456) can0 123#000102030405060708",     // 9 bytes
      "(1699999999.123456) can0 123#R9",                     // remote DLC too large
      "(1699999999.123456) can0 123##1DEAD",                 // CAN FD
      "(1699999999.123456) can0 20000004#0004000000000000",  // error frame
      "(1699999999.123456) can0 123DEAD",                    // no '#'
  };
  for (const std::string& line : bad) {
    auto parsed = parse_candump(line);
    EXPECT_FALSE(parsed.ok()) << "accepted: " << line;
    if (!parsed.ok()) {
      EXPECT_EQ(parsed.error().code, ErrorCode::kInvalidArgument);
    }
  }
}

TEST(CandumpLogger, WritesOneLinePerFrame) {
  const auto path = std::filesystem::temp_directory_path() /
                    ("react_candump_test_" + std::to_string(::getpid()) + ".log");
  {
    auto logger = CandumpLogger::open(path.string());
    ASSERT_TRUE(logger.ok()) << logger.error().message;
    logger.value()->log(kStamp, "can0", make_frame(0x181, {0x37, 0x06}).value());
    logger.value()->log_error(kStamp + 1000, "can0", 0x040, {});
  }
  std::ifstream in(path);
  std::string first;
  std::string second;
  std::string third;
  ASSERT_TRUE(std::getline(in, first));
  ASSERT_TRUE(std::getline(in, second));
  EXPECT_FALSE(std::getline(in, third));
  EXPECT_EQ(first, "(1699999999.123456) can0 181#3706");
  EXPECT_EQ(second, "(1699999999.123457) can0 20000040#0000000000000000");
  std::filesystem::remove(path);
}

TEST(CandumpLogger, UnwritablePathIsAnError) {
  auto logger = CandumpLogger::open("/nonexistent-dir/x/can.log");
  ASSERT_FALSE(logger.ok());
  EXPECT_EQ(logger.error().code, ErrorCode::kIo);
  EXPECT_NE(logger.error().message.find("/nonexistent-dir/x/can.log"), std::string::npos);
}

}  // namespace
}  // namespace react::can
