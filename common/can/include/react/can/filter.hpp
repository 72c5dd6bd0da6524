#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

#include "react/can/error.hpp"
#include "react/can/frame.hpp"

// Receive filters with SocketCAN's semantics (CAN_RAW_FILTER): a frame is delivered when it
// matches at least one filter of the list. The SocketCAN bus hands the list to the kernel; the
// UDP bus applies exactly the same rule in user space (matches() below), so a driver sees the
// same frames on both.
namespace react::can {

// Most filters one bus takes (the kernel's CAN_RAW_FILTER_MAX).
inline constexpr std::size_t kMaxFilters = 512;

// Which identifier length a filter accepts.
enum class FilterFormat : std::uint8_t {
  kAny,       // standard and extended frames (the mask alone decides)
  kStandard,  // only 11-bit frames
  kExtended,  // only 29-bit frames
};

// Matches a frame when (frame.id & mask) == (id & mask) and the frame's format is accepted.
// Remote and data frames are not told apart. The default filter accepts every frame.
struct CanFilter {
  std::uint32_t id = 0;                      // identifier bits to compare; <= 0x1FFFFFFF, <= 0x7FF
                                             //   for kStandard; default 0
  std::uint32_t mask = 0;                    // which bits of the identifier must match;
                                             //   <= 0x1FFFFFFF; default 0 (all frames)
  FilterFormat format = FilterFormat::kAny;  // default any

  // Exactly one identifier of one format (e.g. exact(0x581) for node 1's SDO responses).
  static CanFilter exact(std::uint32_t id, IdFormat format = IdFormat::kStandard);
  // Every frame (the default filter).
  static CanFilter all() { return {}; }

  bool operator==(const CanFilter&) const = default;
};

// Checks ranges; the error names the filter's index in `filters` and the value.
Result<bool> validate(const CanFilter& filter);
// Checks every filter and the count (<= kMaxFilters). An empty list is valid: it receives no
// frames (as in SocketCAN); bus events are still delivered.
Result<bool> validate_filters(std::span<const CanFilter> filters);

// Whether `frame` passes `filter`, computed as the kernel's af_can does.
bool matches(const CanFilter& filter, const CanFrame& frame);
// Whether `frame` passes any filter of the list (false for an empty list).
bool matches_any(std::span<const CanFilter> filters, const CanFrame& frame);

}  // namespace react::can
