// candump log format: exact lines, parsing back, the file logger (its queue, its writer thread,
// a file that blocks).

#include "react/can/candump.hpp"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "test_util.hpp"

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

std::string read_file(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

TEST(CandumpLogger, FlushWritesEverythingQueuedInOrder) {
  const auto path = std::filesystem::temp_directory_path() /
                    ("react_candump_flush_" + std::to_string(::getpid()) + ".log");
  CandumpLoggerOptions options;
  options.flush_interval = std::chrono::hours(1);  // only flush() (or closing) writes
  auto opened = CandumpLogger::open(path.string(), options);
  ASSERT_TRUE(opened.ok()) << opened.error().message;
  CandumpLogger& logger = *opened.value();
  std::vector<std::string> expected;
  for (int i = 0; i < 1000; ++i) {
    const CanFrame frame =
        make_frame(0x180 + static_cast<std::uint32_t>(i % 64), {static_cast<std::uint8_t>(i)})
            .value();
    logger.log(kStamp + i * 1000, "can0", frame);
    expected.push_back(format_candump(kStamp + i * 1000, "can0", frame));
  }
  ASSERT_TRUE(logger.flush());
  EXPECT_EQ(test::complete_lines(read_file(path)), expected);
  EXPECT_EQ(logger.queued(), 1000U);
  EXPECT_EQ(logger.dropped(), 0U);
  EXPECT_TRUE(logger.flush(std::chrono::seconds(0)));  // nothing new: done at once
  opened.value().reset();
  std::filesystem::remove(path);
}

// An interval flush needs nobody to ask: the lines reach the file by themselves.
TEST(CandumpLogger, FlushesPeriodicallyOnItsOwn) {
  const auto path = std::filesystem::temp_directory_path() /
                    ("react_candump_periodic_" + std::to_string(::getpid()) + ".log");
  CandumpLoggerOptions options;
  options.flush_interval = std::chrono::milliseconds(5);
  auto opened = CandumpLogger::open(path.string(), options);
  ASSERT_TRUE(opened.ok()) << opened.error().message;
  opened.value()->log(kStamp, "can0", make_frame(0x181, {0x37}).value());
  const std::string want = "(1699999999.123456) can0 181#37\n";
  const auto deadline = std::chrono::steady_clock::now() + test::kGenerous;
  while (read_file(path) != want && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  EXPECT_EQ(read_file(path), want);
  opened.value().reset();
  std::filesystem::remove(path);
}

// The writer is stuck (a FIFO nobody reads): log() still returns at once, lines past the
// queue are dropped and counted, and once the file takes data again the rest is written.
TEST(CandumpLogger, ABlockedFileDropsAndCountsInsteadOfBlocking) {
  test::StuckFifo fifo((std::filesystem::temp_directory_path() /
                        ("react_candump_fifo_" + std::to_string(::getpid())))
                           .string());
  ASSERT_TRUE(fifo.ok()) << "mkfifo: " << std::strerror(errno);
  CandumpLoggerOptions options;
  options.queue_capacity = 16;
  auto opened = CandumpLogger::open(fifo.path(), options);
  ASSERT_TRUE(opened.ok()) << opened.error().message;
  CandumpLogger& logger = *opened.value();
  constexpr int kLines = 200;  // more than the writer's batch and the queue (16 each) hold
  {
    test::Watchdog watchdog("CandumpLogger::log() with a blocked file");
    for (int i = 0; i < kLines; ++i) {
      logger.log(kStamp, "can0", make_frame(0x100, {static_cast<std::uint8_t>(i)}).value());
    }
    logger.log_error(kStamp, "can0", 0x040, {});
    // The file is stuck, so a flush cannot complete (no time is measured: it never can).
    // Nor can the writer have taken more than a queue's worth before it blocked.
    EXPECT_FALSE(logger.flush(std::chrono::milliseconds(1)));
  }
  const std::uint64_t dropped = logger.dropped();
  EXPECT_GE(dropped, static_cast<std::uint64_t>(kLines) + 1 - 2 * options.queue_capacity);
  EXPECT_EQ(logger.queued() + dropped, static_cast<std::uint64_t>(kLines) + 1);

  std::string data;
  std::thread reader([&] { data = fifo.drain(); });
  EXPECT_TRUE(logger.flush());
  opened.value().reset();  // closes: the reader sees EOF
  reader.join();
  const auto lines = test::complete_lines(data);
  EXPECT_EQ(lines.size() + dropped, static_cast<std::uint64_t>(kLines) + 1);
  ASSERT_FALSE(lines.empty());
  EXPECT_EQ(lines.front(), "(1699999999.123456) can0 100#00");
  for (const std::string& line : lines) {
    EXPECT_TRUE(line.rfind("(1699999999.123456) can0 ", 0) == 0) << line;
  }
}

TEST(CandumpLogger, FileIsCloseOnExec) {
  const auto path = std::filesystem::temp_directory_path() /
                    ("react_candump_cloexec_" + std::to_string(::getpid()) + ".log");
  auto opened = CandumpLogger::open(path.string());
  ASSERT_TRUE(opened.ok()) << opened.error().message;
  int found = 0;
  for (const auto& entry : std::filesystem::directory_iterator("/proc/self/fd")) {
    std::error_code error;
    const auto target = std::filesystem::read_symlink(entry.path(), error);
    if (error || target != path) continue;
    const int fd = std::stoi(entry.path().filename().string());
    EXPECT_NE(::fcntl(fd, F_GETFD) & FD_CLOEXEC, 0) << "fd " << fd;
    ++found;
  }
  EXPECT_EQ(found, 1);
  opened.value().reset();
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
