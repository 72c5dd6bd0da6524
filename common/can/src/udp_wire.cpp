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

namespace {

void put_header(std::uint8_t* out, std::uint8_t version, const Datagram& datagram) {
  std::copy(std::begin(kMagic), std::end(kMagic), out);
  out[4] = version;
  put_u64(&out[8], datagram.bus_hash);
  put_u64(&out[16], datagram.sender);
}

// Flags, DLC, identifier and data of `frame` into the fields at `flags`, `dlc`, `id` and `data`.
void put_frame(const CanFrame& frame, std::uint8_t* flags, std::uint8_t* dlc, std::uint8_t* id,
               std::uint8_t* data) {
  *flags = static_cast<std::uint8_t>((frame.extended() ? kFlagExtended : 0) |
                                     (frame.remote ? kFlagRemote : 0));
  *dlc = frame.dlc;
  put_u32(id, frame.id);
  const auto payload = frame.payload();
  std::copy(payload.begin(), payload.end(), data);
}

// The frame from the fields of a version 1 datagram or a version 2 record (flags already
// checked to be extended/remote bits only); the error says what is wrong, `where` names it.
Result<CanFrame> get_frame(std::uint8_t flags, std::uint8_t dlc, const std::uint8_t* id,
                           const std::uint8_t* data, const std::string& where) {
  CanFrame frame;
  frame.format = (flags & kFlagExtended) != 0 ? IdFormat::kExtended : IdFormat::kStandard;
  frame.remote = (flags & kFlagRemote) != 0;
  frame.dlc = dlc;
  frame.id = get_u32(id);
  if (auto valid = validate(frame); !valid) return reject(where + valid.error().message);
  std::copy(data, data + kMaxDlc, frame.data.begin());
  // Bytes past the payload must be zero: a sender that puts garbage there is broken, and
  // accepting it would make equal frames compare unequal byte for byte.
  const std::size_t used = frame.payload().size();
  if (std::any_of(frame.data.begin() + static_cast<std::ptrdiff_t>(used), frame.data.end(),
                  [](std::uint8_t b) { return b != 0; })) {
    return reject(where + "non-zero bytes past the DLC");
  }
  return frame;
}

// `bytes` holds at least the header (decode_datagram checked).
Result<Datagram> decode_batch(std::span<const std::uint8_t> bytes) {
  const std::size_t count = bytes[5];
  if (count < 2 || count > FrameBatch::kCapacity) {
    return reject("batch of " + std::to_string(count) + " frames, expected 2.." +
                  std::to_string(FrameBatch::kCapacity));
  }
  const std::size_t expected = kBatchHeaderSize + count * kBatchRecordSize;
  if (bytes.size() != expected) {
    return reject("batch of " + std::to_string(count) + " frames in " +
                  std::to_string(bytes.size()) + " bytes, expected " + std::to_string(expected));
  }
  if (bytes[6] != 0 || bytes[7] != 0) return reject("reserved bytes of the batch are not 0");
  Datagram datagram;
  datagram.bus_hash = get_u64(&bytes[8]);
  datagram.sender = get_u64(&bytes[16]);
  for (std::size_t i = 0; i < count; ++i) {
    const std::uint8_t* record = &bytes[kBatchHeaderSize + i * kBatchRecordSize];
    const std::string where = "frame " + std::to_string(i) + " of the batch: ";
    if ((record[0] & ~(kFlagExtended | kFlagRemote)) != 0) {
      return reject(where + "unknown flags " + std::to_string(record[0]));
    }
    if (record[2] != 0 || record[3] != 0) return reject(where + "reserved bytes are not 0");
    auto frame = get_frame(record[0], record[1], &record[4], &record[8], where);
    if (!frame) return frame.error();
    datagram.frames.push_back(*frame);
  }
  return datagram;
}

}  // namespace

EncodedDatagram encode_datagram(const Datagram& datagram) {
  EncodedDatagram out;
  std::uint8_t* bytes = out.bytes.data();
  if (datagram.error) {
    out.size = kDatagramSize;
    put_header(bytes, kDatagramVersion, datagram);
    bytes[5] = kFlagError;
    bytes[6] = kErrorDlc;
    put_u32(&bytes[24], datagram.error->classes);
    std::copy(datagram.error->data.begin(), datagram.error->data.end(), &bytes[28]);
    return out;
  }
  if (datagram.frames.size() <= 1) {
    out.size = kDatagramSize;
    put_header(bytes, kDatagramVersion, datagram);
    const CanFrame frame = datagram.frames.empty() ? CanFrame{} : datagram.frames[0];
    put_frame(frame, &bytes[5], &bytes[6], &bytes[24], &bytes[28]);
    return out;
  }
  out.size = kBatchHeaderSize + datagram.frames.size() * kBatchRecordSize;
  put_header(bytes, kBatchDatagramVersion, datagram);
  bytes[5] = static_cast<std::uint8_t>(datagram.frames.size());
  for (std::size_t i = 0; i < datagram.frames.size(); ++i) {
    std::uint8_t* record = &bytes[kBatchHeaderSize + i * kBatchRecordSize];
    put_frame(datagram.frames[i], &record[0], &record[1], &record[4], &record[8]);
  }
  return out;
}

Result<Datagram> decode_datagram(std::span<const std::uint8_t> bytes) {
  // Both versions start with the 24-byte header; version 1 is longer (36).
  if (bytes.size() < kBatchHeaderSize) {
    return reject(std::to_string(bytes.size()) + " bytes, too short for a datagram");
  }
  if (!std::equal(std::begin(kMagic), std::end(kMagic), bytes.begin())) {
    return reject("bad magic (not a REACT CAN datagram)");
  }
  if (bytes[4] == kBatchDatagramVersion) return decode_batch(bytes);
  if (bytes[4] != kDatagramVersion) {
    return reject("version " + std::to_string(bytes[4]) + ", expected " +
                  std::to_string(kDatagramVersion) + " or " +
                  std::to_string(kBatchDatagramVersion));
  }
  if (bytes.size() != kDatagramSize) {
    return reject(std::to_string(bytes.size()) + " bytes, expected " +
                  std::to_string(kDatagramSize) + " for version 1");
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
  auto frame = get_frame(flags, bytes[6], &bytes[24], &bytes[28], "");
  if (!frame) return frame.error();
  datagram.frames.push_back(*frame);
  return datagram;
}

}  // namespace react::can
