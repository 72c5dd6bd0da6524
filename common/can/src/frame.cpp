#include "react/can/frame.hpp"

#include <algorithm>
#include <cstdio>

namespace react::can {

std::string_view to_string(ErrorCode code) {
  switch (code) {
    case ErrorCode::kInvalidArgument:
      return "invalid_argument";
    case ErrorCode::kUnsupported:
      return "unsupported";
    case ErrorCode::kNoSuchInterface:
      return "no_such_interface";
    case ErrorCode::kInterfaceDown:
      return "interface_down";
    case ErrorCode::kBufferFull:
      return "buffer_full";
    case ErrorCode::kIo:
      return "io";
  }
  return "unknown";
}

namespace {

std::string hex(std::uint32_t value) {
  char buffer[16];
  std::snprintf(buffer, sizeof buffer, "0x%X", value);
  return buffer;
}

Error invalid(std::string message) {
  return Error{ErrorCode::kInvalidArgument, std::move(message)};
}

}  // namespace

std::span<const std::uint8_t> CanFrame::payload() const {
  const std::size_t size = remote ? 0 : std::min<std::size_t>(dlc, kMaxDlc);
  return {data.data(), size};
}

bool operator==(const CanFrame& a, const CanFrame& b) {
  const auto pa = a.payload();
  const auto pb = b.payload();
  return a.id == b.id && a.format == b.format && a.remote == b.remote && a.dlc == b.dlc &&
         std::equal(pa.begin(), pa.end(), pb.begin(), pb.end());
}

Result<bool> validate(const CanFrame& frame) {
  if (frame.format != IdFormat::kStandard && frame.format != IdFormat::kExtended) {
    return invalid("CAN frame: unknown identifier format " +
                   std::to_string(static_cast<int>(frame.format)));
  }
  const std::uint32_t max_id = frame.extended() ? kMaxExtendedId : kMaxStandardId;
  if (frame.id > max_id) {
    return invalid(std::string("CAN frame: identifier ") + hex(frame.id) + " exceeds " +
                   hex(max_id) + " for " + (frame.extended() ? "an extended" : "a standard") +
                   " frame");
  }
  if (frame.dlc > kMaxDlc) {
    return invalid("CAN frame " + hex(frame.id) + ": DLC " + std::to_string(frame.dlc) +
                   " exceeds 8");
  }
  return true;
}

Result<bool> validate_batch(std::span<const CanFrame> frames) {
  for (std::size_t i = 0; i < frames.size(); ++i) {
    if (auto valid = validate(frames[i]); !valid) {
      Error error = valid.error();
      error.message = "frame " + std::to_string(i) + " of the batch: " + error.message;
      return error;
    }
  }
  return true;
}

Result<CanFrame> make_frame(std::uint32_t id, std::span<const std::uint8_t> data, IdFormat format) {
  if (data.size() > kMaxDlc) {
    return invalid("CAN frame " + hex(id) + ": " + std::to_string(data.size()) +
                   " data bytes, at most 8 allowed");
  }
  CanFrame frame;
  frame.id = id;
  frame.format = format;
  frame.dlc = static_cast<std::uint8_t>(data.size());
  std::copy(data.begin(), data.end(), frame.data.begin());
  if (auto valid = validate(frame); !valid) return valid.error();
  return frame;
}

Result<CanFrame> make_frame(std::uint32_t id, std::initializer_list<std::uint8_t> data,
                            IdFormat format) {
  return make_frame(id, std::span<const std::uint8_t>(data.begin(), data.size()), format);
}

Result<CanFrame> make_remote_frame(std::uint32_t id, std::uint8_t dlc, IdFormat format) {
  CanFrame frame;
  frame.id = id;
  frame.format = format;
  frame.remote = true;
  frame.dlc = dlc;
  if (auto valid = validate(frame); !valid) return valid.error();
  return frame;
}

FrameBatch::FrameBatch(std::initializer_list<CanFrame> frames) {
  for (const CanFrame& frame : frames) {
    if (!push_back(frame)) break;
  }
}

bool FrameBatch::push_back(const CanFrame& frame) {
  if (full()) return false;
  frames_[size_++] = frame;
  return true;
}

bool operator==(const FrameBatch& a, const FrameBatch& b) {
  return std::equal(a.begin(), a.end(), b.begin(), b.end());
}

std::string to_string(const CanFrame& frame) {
  static constexpr char kHex[] = "0123456789ABCDEF";
  char buffer[40];
  int length = frame.extended()
                   ? std::snprintf(buffer, sizeof buffer, "%08X#", frame.id & kMaxExtendedId)
                   : std::snprintf(buffer, sizeof buffer, "%03X#", frame.id & kMaxStandardId);
  std::string text(buffer, static_cast<std::size_t>(length));
  if (frame.remote) {
    text += 'R';
    // cansend and candump write the requested length after the R unless it is 0.
    if (frame.dlc > 0 && frame.dlc <= kMaxDlc) text += kHex[frame.dlc];
    return text;
  }
  for (std::uint8_t byte : frame.payload()) {
    text += kHex[byte >> 4];
    text += kHex[byte & 0xF];
  }
  return text;
}

}  // namespace react::can
