#pragma once

#include <string>
#include <string_view>

#include "react/core/result.hpp"

// Errors of the CAN transport: a code a driver can act on (retry later, wait for the interface,
// give up) and a message that names the input or interface and what went wrong.
namespace react::can {

enum class ErrorCode {
  kInvalidArgument,  // a malformed frame, filter, option or interface name
  kUnsupported,      // this host cannot do it (no AF_CAN in the kernel)
  kNoSuchInterface,  // the named interface does not exist (at open)
  kInterfaceDown,    // the interface is down or gone; the bus reconnects by itself
  kBufferFull,       // the transmit queue is full (no ACK on the bus, bus-off): retry later
  kIo,               // any other system call failure (the message carries errno's text)
};

// "invalid_argument", "unsupported", "no_such_interface", "interface_down", "buffer_full", "io".
std::string_view to_string(ErrorCode code);

struct Error {
  ErrorCode code = ErrorCode::kInvalidArgument;
  std::string message;

  bool operator==(const Error&) const = default;
};

// Either a T or an Error. Operations without a value return Result<bool> (true on success).
template <typename T>
using Result = react::Result<T, Error>;

}  // namespace react::can
