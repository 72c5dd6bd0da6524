#include "react/can/udp_wire.hpp"

#include <algorithm>
#include <cstdio>

namespace react::can {
namespace {

constexpr std::uint8_t kMagic[4] = {'R', 'C', 'A', 'N'};
constexpr std::uint8_t kFlagExtended = 0x01;
constexpr std::uint8_t kFlagRemote = 0x02;
constexpr std::uint8_t kFlagError = 0x04;
constexpr std::uint8_t kErrorDlc = 8;  // CAN_ERR_DLC

void put_u32(std::uint8_t* out, std::uint32_t value) {
  for (int i = 0; i < 4; ++i) out[i] = static_cast<std::uint8_t>(value >> (24 - 8 * i));
}
void put_u64(std::uint8_t* out, std::uint64_t value) {
  for (int i = 0; i < 8; ++i) out[i] = static_cast<std::uint8_t>(value >> (56 - 8 * i));
}
std::uint32_t get_u32(const std::uint8_t* in) {
  std::uint32_t value = 0;
  for (int i = 0; i < 4; ++i) value = value << 8 | in[i];
  return value;
}
std::uint64_t get_u64(const std::uint8_t* in) {
  std::uint64_t value = 0;
  for (int i = 0; i < 8; ++i) value = value << 8 | in[i];
  return value;
}

std::string hex(std::uint32_t value) {
  char buffer[16];
  std::snprintf(buffer, sizeof buffer, "%X", value);
  return buffer;
}

Error reject(std::string why) {
  return Error{ErrorCode::kInvalidArgument, "UDP CAN datagram: " + std::move(why)};
}

}  // namespace

std::uint64_t bus_hash(std::string_view bus_name) {
  std::uint64_t hash = 0xcbf29ce484222325ULL;
  for (char c : bus_name) {
    hash ^= static_cast<unsigned char>(c);
    hash *= 0x100000001b3ULL;
  }
  return hash;
}

Result<bool> validate_error_frame(const ErrorFrame& frame) {
  if (frame.classes == 0 || frame.classes > kMaxExtendedId) {
    return Error{ErrorCode::kInvalidArgument,
                 "error frame: error classes 0x" + hex(frame.classes) +
                     " must be 0x1..0x1FFFFFFF (CAN_ERR_* bits without CAN_ERR_FLAG)"};
  }
  return true;
}

std::array<std::uint8_t, kDatagramSize> encode_datagram(const Datagram& datagram) {
  std::array<std::uint8_t, kDatagramSize> out{};
  std::copy(std::begin(kMagic), std::end(kMagic), out.begin());
  out[4] = kDatagramVersion;
  out[7] = 0;
  put_u64(&out[8], datagram.bus_hash);
  put_u64(&out[16], datagram.sender);
  if (datagram.error) {
    out[5] = kFlagError;
    out[6] = kErrorDlc;
    put_u32(&out[24], datagram.error->classes);
    std::copy(datagram.error->data.begin(), datagram.error->data.end(), out.begin() + 28);
    return out;
  }
  const CanFrame& frame = datagram.frame;
  out[5] = static_cast<std::uint8_t>((frame.extended() ? kFlagExtended : 0) |
                                     (frame.remote ? kFlagRemote : 0));
  out[6] = frame.dlc;
  put_u32(&out[24], frame.id);
  const auto payload = frame.payload();
  std::copy(payload.begin(), payload.end(), out.begin() + 28);
  return out;
}

Result<Datagram> decode_datagram(std::span<const std::uint8_t> bytes) {
  if (bytes.size() != kDatagramSize) {
    return reject(std::to_string(bytes.size()) + " bytes, expected " +
                  std::to_string(kDatagramSize));
  }
  if (!std::equal(std::begin(kMagic), std::end(kMagic), bytes.begin())) {
    return reject("bad magic (not a REACT CAN datagram)");
  }
  if (bytes[4] != kDatagramVersion) {
    return reject("version " + std::to_string(bytes[4]) + ", expected " +
                  std::to_string(kDatagramVersion));
  }
  const std::uint8_t flags = bytes[5];
  if ((flags & ~(kFlagExtended | kFlagRemote | kFlagError)) != 0) {
    return reject("unknown flags " + std::to_string(flags));
  }
  if (bytes[7] != 0) return reject("reserved byte is " + std::to_string(bytes[7]));
  Datagram datagram;
  datagram.bus_hash = get_u64(&bytes[8]);
  datagram.sender = get_u64(&bytes[16]);
  if ((flags & kFlagError) != 0) {
    // SocketCAN's error frame has no format or RTR of its own: any other flag is a broken sender.
    if (flags != kFlagError) return reject("error frame with other flags " + std::to_string(flags));
    if (bytes[6] != kErrorDlc) {
      return reject("error frame with DLC " + std::to_string(bytes[6]) + ", expected 8");
    }
    ErrorFrame error;
    error.classes = get_u32(&bytes[24]);
    if (auto valid = validate_error_frame(error); !valid) return reject(valid.error().message);
    std::copy(bytes.begin() + 28, bytes.end(), error.data.begin());
    datagram.error = error;
    return datagram;
  }
  CanFrame& frame = datagram.frame;
  frame.format = (flags & kFlagExtended) != 0 ? IdFormat::kExtended : IdFormat::kStandard;
  frame.remote = (flags & kFlagRemote) != 0;
  frame.dlc = bytes[6];
  frame.id = get_u32(&bytes[24]);
  if (auto valid = validate(frame); !valid) return reject(valid.error().message);
  std::copy(bytes.begin() + 28, bytes.end(), frame.data.begin());
  // Bytes past the payload must be zero: a sender that puts garbage there is broken, and
  // accepting it would make equal frames compare unequal byte for byte.
  const std::size_t used = frame.payload().size();
  if (std::any_of(frame.data.begin() + static_cast<std::ptrdiff_t>(used), frame.data.end(),
                  [](std::uint8_t b) { return b != 0; })) {
    return reject("non-zero bytes past the DLC");
  }
  return datagram;
}

}  // namespace react::can
