// The driver <-> virtual drive scenarios (scenarios.hpp) over the in-memory loopback bus
// and over react_can's real user-space UDP bus, two CanBus objects on one bus name per test.

#include "scenarios.hpp"

namespace react::canopen::test {
namespace {

REACT_CANOPEN_DRIVER_SCENARIOS(DriverLoopback, loopback_factory())
REACT_CANOPEN_DRIVER_SCENARIOS(
    DriverUdp, udp_factory(::testing::UnitTest::GetInstance()->current_test_info()->name()))

}  // namespace
}  // namespace react::canopen::test
