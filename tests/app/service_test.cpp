#include "react/app/service.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <array>
#include <cstdlib>
#include <string>

#include "notify_socket.hpp"

namespace react::app {
namespace {

using std::chrono::milliseconds;
using Clock = std::chrono::steady_clock;

// The environment systemd gives a Type=notify service with WatchdogSec, pointing at a socket
// the test owns; restored when the test ends.
class ServiceEnvironment {
 public:
  explicit ServiceEnvironment(const test::NotifySocket& socket, const char* watchdog_usec) {
    setenv("NOTIFY_SOCKET", socket.path().c_str(), 1);
    if (watchdog_usec != nullptr) {
      setenv("WATCHDOG_USEC", watchdog_usec, 1);
      setenv("WATCHDOG_PID", std::to_string(getpid()).c_str(), 1);
    }
  }
  ~ServiceEnvironment() {
    unsetenv("NOTIFY_SOCKET");
    unsetenv("WATCHDOG_USEC");
    unsetenv("WATCHDOG_PID");
  }
};

TEST(ServiceNotifier, OutsideSystemdSendsNothing) {
  unsetenv("NOTIFY_SOCKET");
  ServiceNotifier notifier;
  EXPECT_FALSE(notifier.enabled());
  EXPECT_FALSE(notifier.watchdog_interval());
  notifier.ready("running");  // no socket: nothing to send to, and no error
  notifier.stopping();
}

TEST(ServiceNotifier, SendsTheStatesToTheNotifySocket) {
  test::NotifySocket socket;
  ServiceEnvironment environment(socket, "2000000");
  ServiceNotifier notifier;
  ASSERT_TRUE(notifier.enabled());
  ASSERT_TRUE(notifier.watchdog_interval());
  EXPECT_EQ(*notifier.watchdog_interval(), std::chrono::seconds(2));

  notifier.ready("robot 3 on bus can0");
  std::optional<test::Notification> n = socket.receive(milliseconds(5000));
  ASSERT_TRUE(n);
  EXPECT_EQ(n->pid, getpid());
  EXPECT_EQ(n->text, "READY=1\nSTATUS=robot 3 on bus can0");
  notifier.watchdog();
  n = socket.receive(milliseconds(5000));
  ASSERT_TRUE(n);
  EXPECT_EQ(n->text, "WATCHDOG=1");
  notifier.stopping();
  n = socket.receive(milliseconds(5000));
  ASSERT_TRUE(n);
  EXPECT_EQ(n->text, "STOPPING=1");
}

TEST(ServiceNotifier, TheWatchdogIsAnotherProcessesWhenItsPidDiffers) {
  test::NotifySocket socket;
  ServiceEnvironment environment(socket, "2000000");
  setenv("WATCHDOG_PID", std::to_string(getpid() + 1).c_str(), 1);
  ServiceNotifier notifier;
  EXPECT_TRUE(notifier.enabled());
  EXPECT_FALSE(notifier.watchdog_interval());
}

// READY=1 once both loops have run; then a ping every half interval while both run, none once
// one of them stalls (its name is returned), and pings again when it runs again.
TEST(LoopWatchdog, PingsOnlyWhileEveryLoopRuns) {
  test::NotifySocket socket;
  ServiceEnvironment environment(socket, "1000000");  // WatchdogSec=1
  ServiceNotifier notifier;
  LoopWatchdog watchdog(notifier, {"planning", "control"}, "driving");
  EXPECT_EQ(watchdog.period(milliseconds(500)), milliseconds(250));

  const Clock::time_point t0{};
  std::array<std::uint64_t, 2> cycles{1, 0};
  EXPECT_EQ(watchdog.update(cycles, t0), "");
  EXPECT_FALSE(watchdog.ready());
  EXPECT_FALSE(socket.receive(milliseconds(0))) << "no READY=1 before the control loop ran";

  cycles = {2, 1};
  EXPECT_EQ(watchdog.update(cycles, t0 + milliseconds(100)), "");
  ASSERT_TRUE(watchdog.ready());
  std::optional<test::Notification> n = socket.receive(milliseconds(5000));
  ASSERT_TRUE(n);
  EXPECT_EQ(n->text, "READY=1\nSTATUS=driving");

  cycles = {4, 3};
  EXPECT_EQ(watchdog.update(cycles, t0 + milliseconds(400)), "");  // not due: 0.3 s since READY
  EXPECT_FALSE(socket.receive(milliseconds(0)));
  EXPECT_EQ(watchdog.update(cycles, t0 + milliseconds(600)), "");
  n = socket.receive(milliseconds(5000));
  ASSERT_TRUE(n);
  EXPECT_EQ(n->text, "WATCHDOG=1");
  EXPECT_EQ(watchdog.pings(), 1u);

  cycles = {9, 3};  // the control loop stalls
  EXPECT_EQ(watchdog.update(cycles, t0 + milliseconds(1200)), "control");
  EXPECT_EQ(watchdog.update(cycles, t0 + milliseconds(1800)), "control");
  EXPECT_FALSE(socket.receive(milliseconds(0))) << "a ping while the control loop stalls";
  EXPECT_EQ(watchdog.pings(), 1u);

  cycles = {12, 4};
  EXPECT_EQ(watchdog.update(cycles, t0 + milliseconds(2000)), "");
  n = socket.receive(milliseconds(5000));
  ASSERT_TRUE(n);
  EXPECT_EQ(n->text, "WATCHDOG=1");
  EXPECT_EQ(watchdog.pings(), 2u);
}

TEST(LoopWatchdog, WithoutTheWatchdogOnlyReadyIsSent) {
  test::NotifySocket socket;
  ServiceEnvironment environment(socket, nullptr);
  ServiceNotifier notifier;
  LoopWatchdog watchdog(notifier, {"manager"});
  EXPECT_EQ(watchdog.period(milliseconds(500)), milliseconds(500));
  const Clock::time_point t0{};
  const std::array<std::uint64_t, 1> first{1};
  watchdog.update(first, t0);
  std::optional<test::Notification> n = socket.receive(milliseconds(5000));
  ASSERT_TRUE(n);
  EXPECT_EQ(n->text, "READY=1");
  const std::array<std::uint64_t, 1> later{100};
  EXPECT_EQ(watchdog.update(later, t0 + std::chrono::seconds(60)), "");
  EXPECT_FALSE(socket.receive(milliseconds(0)));
}

TEST(LoopWatchdog, RefusesAWrongNumberOfCounts) {
  unsetenv("NOTIFY_SOCKET");
  ServiceNotifier notifier;
  EXPECT_THROW(LoopWatchdog(notifier, {}), std::invalid_argument);
  LoopWatchdog watchdog(notifier, {"planning", "control"});
  const std::array<std::uint64_t, 1> one{1};
  EXPECT_THROW(watchdog.update(one, Clock::time_point{}), std::invalid_argument);
}

}  // namespace
}  // namespace react::app
