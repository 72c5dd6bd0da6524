#include "posix.hpp"

#include <algorithm>
#include <cctype>
#include <ctime>

namespace react::can::detail {

ssize_t receive_one(int fd, void* buffer, std::size_t size, ControlInfo& info, bool& truncated) {
  iovec iov{};
  iov.iov_base = buffer;
  iov.iov_len = size;
  // Room for a timespec and a drop counter, aligned as the kernel writes control messages.
  alignas(cmsghdr) unsigned char
      control[CMSG_SPACE(sizeof(timespec)) + CMSG_SPACE(sizeof(std::uint32_t))];
  msghdr message{};
  message.msg_iov = &iov;
  message.msg_iovlen = 1;
  message.msg_control = control;
  message.msg_controllen = sizeof control;
  const ssize_t received = ::recvmsg(fd, &message, MSG_DONTWAIT | MSG_TRUNC);
  if (received < 0) return received;
  truncated = (message.msg_flags & MSG_TRUNC) != 0 || static_cast<std::size_t>(received) > size;
  for (cmsghdr* header = CMSG_FIRSTHDR(&message); header != nullptr;
       header = CMSG_NXTHDR(&message, header)) {
    if (header->cmsg_level != SOL_SOCKET) continue;
    // memcpy: CMSG_DATA is only byte-aligned as far as the compiler knows.
    if (header->cmsg_type == SO_TIMESTAMPNS && header->cmsg_len >= CMSG_LEN(sizeof(timespec))) {
      timespec ts{};
      std::memcpy(&ts, CMSG_DATA(header), sizeof ts);
      info.stamp = static_cast<TimeNs>(ts.tv_sec) * kNanosecondsPerSecond + ts.tv_nsec;
    } else if (header->cmsg_type == SO_RXQ_OVFL &&
               header->cmsg_len >= CMSG_LEN(sizeof(std::uint32_t))) {
      std::uint32_t count = 0;
      std::memcpy(&count, CMSG_DATA(header), sizeof count);
      info.drop_count = count;
    }
  }
  return received;
}

Result<bool> validate_interface_name(BusKind kind, const std::string& name) {
  const bool socketcan = kind == BusKind::kSocketCan;
  const std::string what = socketcan ? "SocketCAN interface" : "UDP CAN bus name";
  // IFNAMSIZ - 1 for the kernel; a generous bound for the UDP bus so names stay printable.
  const std::size_t max_length = socketcan ? 15 : 64;
  auto invalid = [&](const std::string& why) {
    return Error{ErrorCode::kInvalidArgument, what + " '" + name + "': " + why};
  };
  if (name.empty()) return Error{ErrorCode::kInvalidArgument, what + ": name is empty"};
  if (name.size() > max_length) {
    return invalid("name is " + std::to_string(name.size()) + " characters, at most " +
                   std::to_string(max_length) + " allowed");
  }
  if (std::any_of(name.begin(), name.end(),
                  [](unsigned char c) { return std::isspace(c) != 0 || std::iscntrl(c) != 0; })) {
    return invalid("name contains whitespace or control characters");
  }
  if (socketcan && (name == "." || name == ".." || name.find_first_of("/:") != std::string::npos)) {
    return invalid("not a valid Linux interface name (no '/', ':', '.' or '..')");
  }
  return true;
}

}  // namespace react::can::detail
