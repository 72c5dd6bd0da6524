#include "react/can/udp_wire.hpp"

#include <algorithm>

namespace react::can {
namespace {

constexpr std::uint8_t kMagic[4] = {'R', 'C', 'A', 'N'};
constexpr std::uint8_t kFlagExtended = 0x01;
constexpr std::uint8_t kFlagRemote = 0x02;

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

std::array<std::uint8_t, kDatagramSize> encode_datagram(const Datagram& datagram) {
  std::array<std::uint8_t, kDatagramSize> out{};
  const CanFrame& frame = datagram.frame;
  std::copy(std::begin(kMagic), std::end(kMagic), out.begin());
  out[4] = kDatagramVersion;
  out[5] = static_cast<std::uint8_t>((frame.extended() ? kFlagExtended : 0) |
                                     (frame.remote ? kFlagRemote : 0));
  out[6] = frame.dlc;
  out[7] = 0;
  put_u64(&out[8], datagram.bus_hash);
  put_u64(&out[16], datagram.sender);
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
  if ((flags & ~(kFlagExtended | kFlagRemote)) != 0) {
    return reject("unknown flags " + std::to_string(flags));
  }
  if (bytes[7] != 0) return reject("reserved byte is " + std::to_string(bytes[7]));
  Datagram datagram;
  datagram.bus_hash = get_u64(&bytes[8]);
  datagram.sender = get_u64(&bytes[16]);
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
