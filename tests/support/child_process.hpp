#pragma once

#include <sys/types.h>

#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

// A child process for tests that need two real processes: started with posix_spawn, its
// stdout readable line by line, killed (SIGKILL) and reaped when the object goes away.
namespace react::test {

enum class Stderr : std::uint8_t {
  kInherit,  // the test's own
  kCapture,  // a file of the child's own (removed with the object), read by stderr_text()
};

class ChildProcess {
 public:
  // Starts `argv[0]` with `argv` and the current environment plus `extra_env` ("NAME=value",
  // overriding an inherited NAME).
  ChildProcess(const std::vector<std::string>& argv, const std::vector<std::string>& extra_env,
               Stderr stderr_to = Stderr::kInherit);
  ~ChildProcess();
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  // The next line of the child's stdout, or nullopt on end of file or after `timeout`.
  std::optional<std::string> read_line(std::chrono::milliseconds timeout);
  // Reads lines until one equals `line`; false on end of file or timeout.
  bool wait_for_line(const std::string& line, std::chrono::milliseconds timeout);
  // Every line until the child closes its stdout (or `timeout` passes between two lines).
  std::vector<std::string> remaining_lines(std::chrono::milliseconds timeout);
  // What it wrote to stderr so far (Stderr::kCapture; else empty).
  std::string stderr_text() const;

  void signal(int signal_number);
  // Waits for the child to exit; its exit code, or 128 + signal, or nullopt after `timeout`.
  std::optional<int> wait(std::chrono::milliseconds timeout);

  pid_t pid() const { return pid_; }

 private:
  pid_t pid_ = -1;
  int stdout_fd_ = -1;
  std::string pending_;
  std::optional<int> exit_code_;
  std::string stderr_file_;  // empty unless captured
};

// What a command wrote and how it ended (run_command).
struct CommandOutput {
  int code = -1;    // its exit code; -1: it did not end within the timeout
  std::string out;  // stdout
  std::string err;  // stderr
};

// Runs `argv` (argv[0] a path, or /usr/bin/env NAME ...) to its end, at most `timeout` between
// two lines and for the exit.
CommandOutput run_command(const std::vector<std::string>& argv,
                          std::chrono::milliseconds timeout = std::chrono::seconds(60));

// A DDS domain id for this test process, so that tests running in parallel do not see each
// other's samples: derived from the process id.
int test_domain_id();

}  // namespace react::test
