#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <span>
#include <string>

#include "react/can/error.hpp"

// Classical CAN 2.0 frames (no CAN FD): what every CanBus sends and receives.
namespace react::can {

inline constexpr std::uint32_t kMaxStandardId = 0x7FF;       // 11-bit identifiers (CAN 2.0A)
inline constexpr std::uint32_t kMaxExtendedId = 0x1FFFFFFF;  // 29-bit identifiers (CAN 2.0B)
inline constexpr std::uint8_t kMaxDlc = 8;                   // classical CAN carries 0..8 bytes

// Identifier length of a frame.
enum class IdFormat : std::uint8_t {
  kStandard,  // 11-bit identifier (SFF); CANopen uses these
  kExtended,  // 29-bit identifier (EFF)
};

// One frame. A plain struct so codecs can fill it field by field; validate() (or send(), which
// calls it) checks the invariants. Frames a CanBus returns are always valid and their bytes past
// `dlc` are zero.
struct CanFrame {
  std::uint32_t id = 0;                      // <= 0x7FF (standard) or <= 0x1FFFFFFF (extended);
                                             //   the bare identifier, no SocketCAN flag bits
  IdFormat format = IdFormat::kStandard;     // default standard (11-bit)
  bool remote = false;                       // remote transmission request: no data on the wire,
                                             //   `dlc` is the length requested; default false
  std::uint8_t dlc = 0;                      // data length code 0..8; default 0
  std::array<std::uint8_t, kMaxDlc> data{};  // data[0..dlc); bytes past dlc are ignored

  bool extended() const { return format == IdFormat::kExtended; }
  // The data bytes the frame carries: data[0..dlc), empty for a remote frame.
  std::span<const std::uint8_t> payload() const;

  // Compares identifier, format, RTR flag, DLC and payload; bytes past the payload do not count.
  friend bool operator==(const CanFrame& a, const CanFrame& b);
};

// Checks the identifier range for its format and the DLC; the error names the offending value.
Result<bool> validate(const CanFrame& frame);

// validate() for each of `frames`; the error names the first invalid one's index.
Result<bool> validate_batch(std::span<const CanFrame> frames);

// A data frame carrying `data` (0..8 bytes).
Result<CanFrame> make_frame(std::uint32_t id, std::span<const std::uint8_t> data,
                            IdFormat format = IdFormat::kStandard);
// The same from a brace list: make_frame(0x601, {0x40, 0x41, 0x60, 0x00}).
Result<CanFrame> make_frame(std::uint32_t id, std::initializer_list<std::uint8_t> data,
                            IdFormat format = IdFormat::kStandard);
// A remote (RTR) frame requesting `dlc` bytes.
Result<CanFrame> make_remote_frame(std::uint32_t id, std::uint8_t dlc,
                                   IdFormat format = IdFormat::kStandard);

// Up to kCapacity frames in order, without allocation: what one participant puts on the bus at
// one instant (a driver's heartbeat and RPDOs of one cycle), sent together by
// CanBus::send_batch().
class FrameBatch {
 public:
  static constexpr std::size_t kCapacity = 16;

  FrameBatch() = default;
  // The first kCapacity of `frames`.
  FrameBatch(std::initializer_list<CanFrame> frames);

  // Appends `frame`; false (and the batch unchanged) when it is full.
  bool push_back(const CanFrame& frame);
  void clear() { size_ = 0; }

  std::size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  bool full() const { return size_ == kCapacity; }
  const CanFrame& operator[](std::size_t i) const { return frames_[i]; }
  std::span<const CanFrame> frames() const { return {frames_.data(), size_}; }
  const CanFrame* begin() const { return frames_.data(); }
  const CanFrame* end() const { return frames_.data() + size_; }

  // The same frames in the same order.
  friend bool operator==(const FrameBatch& a, const FrameBatch& b);

 private:
  std::array<CanFrame, kCapacity> frames_{};
  std::size_t size_ = 0;
};

// The frame in candump/cansend notation: "123#DEADBEEF", "1ABCDEF0#", "123#R", "123#R4".
std::string to_string(const CanFrame& frame);

}  // namespace react::can
