#pragma once

#include <sys/types.h>

#include <chrono>
#include <filesystem>
#include <optional>
#include <string>

// The service manager's end of sd_notify(3) for tests: a unix datagram socket the test owns, to
// give a process as NOTIFY_SOCKET. Each message arrives with its sender's pid (SO_PASSCRED).
namespace react::test {

struct Notification {
  pid_t pid = 0;     // the sender
  std::string text;  // e.g. "READY=1\nSTATUS=..." or "WATCHDOG=1"
};

class NotifySocket {
 public:
  NotifySocket();  // bound to a fresh path under the system temp dir; throws on failure
  ~NotifySocket();
  NotifySocket(const NotifySocket&) = delete;
  NotifySocket& operator=(const NotifySocket&) = delete;

  const std::filesystem::path& path() const { return path_; }
  // "NOTIFY_SOCKET=<path>", for a child's environment.
  std::string environment() const { return "NOTIFY_SOCKET=" + path_.string(); }

  // The next message, or nullopt after `timeout`.
  std::optional<Notification> receive(std::chrono::milliseconds timeout);
  // Messages until one from `pid` (0: anyone) contains `line` as a whole line; nullopt after
  // `timeout` in all.
  std::optional<Notification> wait_for(const std::string& line, pid_t pid,
                                       std::chrono::milliseconds timeout);
  // Drops what has arrived so far; returns how many messages that was.
  int drain();

 private:
  std::filesystem::path dir_;
  std::filesystem::path path_;
  int fd_ = -1;
};

// Whether `text` (newline-separated assignments) has `line` as one of its lines.
bool has_line(const std::string& text, const std::string& line);

}  // namespace react::test
