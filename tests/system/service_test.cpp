// The three processes as systemd Type=notify services (deploy/systemd): each gets a real
// NOTIFY_SOCKET (a unix datagram socket this test owns) and WatchdogSec=1 through WATCHDOG_USEC,
// as systemd gives them, and must send READY=1 once its loops run, WATCHDOG=1 while they run,
// none while it is frozen (SIGSTOP), pings again when it goes on, and STOPPING=1 on SIGTERM.

#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <ostream>
#include <string>
#include <thread>
#include <vector>

#include "child_process.hpp"
#include "notify_socket.hpp"
#include "system_run.hpp"

namespace react::test {
namespace {

using std::chrono::milliseconds;
using std::chrono::seconds;

const std::filesystem::path kBin = std::filesystem::path(REACT_BINARY_DIR) / "bin";
const std::filesystem::path kScenario =
    std::filesystem::path(REACT_SOURCE_DIR) / "config/scenarios/transition.yaml";

struct Service {
  const char* name;
  std::vector<std::string> args;  // after the executable, before --config
  int exit_code;                  // on SIGTERM
};

void PrintTo(const Service& service, std::ostream* os) { *os << service.name; }

class NotifyingProcess : public ::testing::TestWithParam<Service> {};

TEST_P(NotifyingProcess, SendsReadyWatchdogAndStopping) {
  const Service& service = GetParam();
  const std::string stem = "notify-" + std::to_string(getpid()) + "-" + service.name;
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / stem;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::filesystem::path config = write_test_config(dir, stem);

  NotifySocket socket;
  std::vector<std::string> argv = {(kBin / service.name).string()};
  argv.insert(argv.end(), service.args.begin(), service.args.end());
  argv.insert(argv.end(), {"--config", config.string()});
  ChildProcess child(argv,
                     {socket.environment(), "WATCHDOG_USEC=1000000",
                      "REACT_DOMAIN_ID=" + std::to_string(test_domain_id())},
                     Stderr::kCapture);

  const auto ready = socket.wait_for("READY=1", child.pid(), seconds(60));
  ASSERT_TRUE(ready) << child.stderr_text();
  EXPECT_NE(ready->text.find("STATUS="), std::string::npos) << ready->text;
  for (int i = 0; i < 2; ++i) {
    ASSERT_TRUE(socket.wait_for("WATCHDOG=1", child.pid(), seconds(30))) << child.stderr_text();
  }

  // Frozen, its loops stalled: no ping however long it stands (two watchdog intervals here,
  // after which systemd would have restarted it).
  child.signal(SIGSTOP);
  std::this_thread::sleep_for(milliseconds(200));  // a ping sent just before the stop
  socket.drain();
  std::this_thread::sleep_for(seconds(2));
  EXPECT_EQ(socket.drain(), 0) << "pings while frozen";
  child.signal(SIGCONT);
  EXPECT_TRUE(socket.wait_for("WATCHDOG=1", child.pid(), seconds(30))) << child.stderr_text();

  child.signal(SIGTERM);
  EXPECT_TRUE(socket.wait_for("STOPPING=1", child.pid(), seconds(30))) << child.stderr_text();
  EXPECT_EQ(child.wait(seconds(60)), service.exit_code) << child.stderr_text();
  std::filesystem::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(
    All, NotifyingProcess,
    ::testing::Values(Service{"react_agent", {"--robot-id", "1"}, 0},
                      Service{"react_manager", {"--scenario", kScenario.string()}, 0},
                      // Interrupted before the end of its run: 130 (as from a shell).
                      Service{"react_sim_bridge",
                              {"--scenario", kScenario.string(), "--start-timeout", "600"},
                              130}),
    [](const ::testing::TestParamInfo<Service>& param) { return std::string(param.param.name); });

}  // namespace
}  // namespace react::test
