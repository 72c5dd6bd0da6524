// The driver <-> virtual drive scenarios over real SocketCAN, on the vcan interface named by
// REACT_VCAN_INTERFACES (its first entry; default vcan0), plus a bus-off error frame reaching
// the driver. CTest runs this binary through tools/uml/run_in_uml.sh: natively where the host
// has vcan, inside user-mode Linux where it has not. Each test opens two raw sockets on the
// interface; the runner gives the binary the interface to itself.

#include <gtest/gtest.h>
#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cstdlib>
#include <sstream>

#include "scenarios.hpp"

namespace react::canopen::test {
namespace {

std::string vcan_interface() {
  const char* env = std::getenv("REACT_VCAN_INTERFACES");
  std::stringstream list(env != nullptr && *env != '\0' ? env : "vcan0");
  std::string name;
  std::getline(list, name, ',');
  return name.empty() ? "vcan0" : name;
}

// Fails the test (not skips) when there is no SocketCAN here: ctest runs this in UML.
BusFactory vcan() {
  const int probe = ::socket(PF_CAN, SOCK_RAW, CAN_RAW);
  if (probe < 0) {
    ADD_FAILURE() << "this kernel has no SocketCAN: run this binary through "
                     "tools/uml/run_in_uml.sh (ctest -L can_vcan does)";
  } else {
    ::close(probe);
  }
  if (::if_nametoindex(vcan_interface().c_str()) == 0) {
    ADD_FAILURE() << "no interface " << vcan_interface();
  }
  return socketcan_factory(vcan_interface());
}

REACT_CANOPEN_DRIVER_SCENARIOS(DriverVcan, vcan())

// What CanBus cannot send: an error frame, as a controller's driver would report bus-off.
bool send_error_frame(const std::string& interface, std::uint32_t classes) {
  const int fd = ::socket(PF_CAN, SOCK_RAW, CAN_RAW);
  if (fd < 0) return false;
  sockaddr_can address{};
  address.can_family = AF_CAN;
  address.can_ifindex = static_cast<int>(::if_nametoindex(interface.c_str()));
  bool ok = ::bind(fd, reinterpret_cast<sockaddr*>(&address), sizeof address) == 0;
  if (ok) {
    can_frame frame{};
    frame.can_id = CAN_ERR_FLAG | classes;
    frame.len = CAN_ERR_DLC;
    ok = ::write(fd, &frame, sizeof frame) == static_cast<ssize_t>(sizeof frame);
  }
  ::close(fd);
  return ok;
}

TEST(DriverVcan, BusOffErrorFrameIsReported) {
  Rig rig(vcan());
  ASSERT_TRUE(rig.bring_up()) << rig.driver->status().last_error;
  ASSERT_TRUE(send_error_frame(vcan_interface(), CAN_ERR_BUSOFF));
  // The error frame takes real time to arrive: step until it has (bounded in real time).
  const auto deadline = std::chrono::steady_clock::now() + kGenerous;
  while ((rig.driver->status().faults & driver_fault::kBusOff) == 0 &&
         std::chrono::steady_clock::now() < deadline) {
    rig.sim.step();
  }
  const DriverStatus& status = rig.driver->status();
  EXPECT_NE(status.faults & driver_fault::kBusOff, 0U);
  EXPECT_NE(status.text.find("CAN bus-off"), std::string::npos) << status.text;
  ASSERT_TRUE(send_error_frame(vcan_interface(), CAN_ERR_RESTARTED));
  const auto again = std::chrono::steady_clock::now() + kGenerous;
  while ((rig.driver->status().faults & driver_fault::kBusOff) != 0 &&
         std::chrono::steady_clock::now() < again) {
    rig.sim.step();
  }
  EXPECT_EQ(status.faults & driver_fault::kBusOff, 0U) << status.text;
  EXPECT_NE(status.latched_faults & driver_fault::kBusOff, 0U);
}

}  // namespace
}  // namespace react::canopen::test
