// Bus options from the fleet configuration, and SocketCAN argument checks that hold on any host
// (the SocketCAN behaviour itself is tested on vcan: socketcan_vcan_test.cpp).

#include <gtest/gtest.h>

#include "react/can/bus.hpp"
#include "react/can/config.hpp"

namespace react::can {
namespace {

TEST(BusOptions, FromFleetConfig) {
  config::CanConfig socketcan;
  socketcan.bus = config::CanBusKind::kSocketCan;
  socketcan.interface = "can0";
  BusOptions options = bus_options(socketcan);
  EXPECT_EQ(options.kind, BusKind::kSocketCan);
  EXPECT_EQ(options.interface, "can0");
  EXPECT_EQ(options.filters, std::vector<CanFilter>{CanFilter::all()});
  EXPECT_TRUE(options.log_file.empty());

  config::CanConfig udp;
  udp.bus = config::CanBusKind::kUdp;
  udp.interface = "robot3";
  options = bus_options(udp);
  EXPECT_EQ(options.kind, BusKind::kUdp);
  EXPECT_EQ(options.interface, "robot3");
  EXPECT_EQ(to_string(options.kind), "udp");
  EXPECT_FALSE(options.udp.allow_non_loopback);
}

// The fleet file has no log setting; the process passes one from its command line.
TEST(BusOptions, FromFleetConfigWithALogFile) {
  config::CanConfig udp;
  udp.bus = config::CanBusKind::kUdp;
  udp.interface = "robot3";
  const BusOptions options = bus_options(udp, "/var/log/react/robot3.can.log");
  EXPECT_EQ(options.kind, BusKind::kUdp);
  EXPECT_EQ(options.interface, "robot3");
  EXPECT_EQ(options.log_file, "/var/log/react/robot3.can.log");
  EXPECT_TRUE(bus_options(udp, "").log_file.empty());
}

// Buses that do not wait in receive() (test doubles) need not implement wake() and
// inject_error(): the defaults do nothing and refuse.
TEST(CanBusDefaults, WakeAndInjectErrorHaveDefaults) {
  class Minimal final : public CanBus {
   public:
    Result<bool> send(const CanFrame&) override { return true; }
    Received receive(std::chrono::nanoseconds) override { return {}; }
    Result<bool> set_filters(std::span<const CanFilter>) override { return true; }
    BusState state() const override { return BusState::kErrorActive; }
    BusStats stats() const override { return {}; }
    BusKind kind() const override { return BusKind::kUdp; }
    const std::string& interface() const override { return name_; }

   private:
    std::string name_ = "minimal";
  };
  Minimal bus;
  bus.wake();
  auto injected = bus.inject_error(bus_off_frame());
  ASSERT_FALSE(injected.ok());
  EXPECT_EQ(injected.error().code, ErrorCode::kUnsupported);
  EXPECT_NE(injected.error().message.find("minimal"), std::string::npos);
}

TEST(SocketCanOptions, InterfaceNameLongerThan15IsRejected) {
  BusOptions options;
  options.kind = BusKind::kSocketCan;
  options.interface = "a-very-long-can0";  // 16 characters: more than IFNAMSIZ - 1
  auto opened = open_bus(options);
  ASSERT_FALSE(opened.ok());
  EXPECT_EQ(opened.error().code, ErrorCode::kInvalidArgument);
  EXPECT_NE(opened.error().message.find("16 characters, at most 15"), std::string::npos)
      << opened.error().message;
}

TEST(SocketCanOptions, MalformedNamesAreRejected) {
  BusOptions options;
  options.kind = BusKind::kSocketCan;
  for (const char* name : {"", "can/0", "can:0", ".", "..", "can 0"}) {
    options.interface = name;
    auto opened = open_bus(options);
    ASSERT_FALSE(opened.ok()) << name;
    EXPECT_EQ(opened.error().code, ErrorCode::kInvalidArgument) << name;
  }
}

// On this host either the kernel has no CAN at all or the interface does not exist: both are
// clear errors, never a crash or a bus that silently does nothing.
TEST(SocketCanOptions, MissingKernelSupportOrInterfaceIsAnError) {
  BusOptions options;
  options.kind = BusKind::kSocketCan;
  options.interface = "reactnocan9";
  auto opened = open_bus(options);
  ASSERT_FALSE(opened.ok());
  const ErrorCode code = opened.error().code;
  EXPECT_TRUE(code == ErrorCode::kUnsupported || code == ErrorCode::kNoSuchInterface)
      << opened.error().message;
  EXPECT_NE(opened.error().message.find("reactnocan9"), std::string::npos);
}

TEST(ErrorCodes, HaveNames) {
  EXPECT_EQ(to_string(ErrorCode::kInterfaceDown), "interface_down");
  EXPECT_EQ(to_string(ErrorCode::kBufferFull), "buffer_full");
  EXPECT_EQ(to_string(BusKind::kSocketCan), "socketcan");
}

}  // namespace
}  // namespace react::can
