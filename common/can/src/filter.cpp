#include "react/can/filter.hpp"

#include <cstdio>

namespace react::can {
namespace {

// SocketCAN's identifier flags (linux/can.h), spelled out here so the pure filter code needs no
// kernel header; socketcan_bus.cpp checks they agree.
constexpr std::uint32_t kEffFlag = 0x80000000U;
constexpr std::uint32_t kRtrFlag = 0x40000000U;

std::string hex(std::uint32_t value) {
  char buffer[16];
  std::snprintf(buffer, sizeof buffer, "0x%X", value);
  return buffer;
}

// The identifier as af_can sees it: bare id plus the EFF and RTR flags.
std::uint32_t kernel_id(const CanFrame& frame) {
  return frame.id | (frame.extended() ? kEffFlag : 0U) | (frame.remote ? kRtrFlag : 0U);
}

}  // namespace

CanFilter CanFilter::exact(std::uint32_t id, IdFormat format) {
  CanFilter filter;
  filter.id = id;
  filter.format = format == IdFormat::kExtended ? FilterFormat::kExtended : FilterFormat::kStandard;
  filter.mask = format == IdFormat::kExtended ? kMaxExtendedId : kMaxStandardId;
  return filter;
}

Result<bool> validate(const CanFilter& filter) {
  auto invalid = [](std::string message) {
    return Error{ErrorCode::kInvalidArgument, std::move(message)};
  };
  if (filter.format != FilterFormat::kAny && filter.format != FilterFormat::kStandard &&
      filter.format != FilterFormat::kExtended) {
    return invalid("CAN filter: unknown format " + std::to_string(static_cast<int>(filter.format)));
  }
  if (filter.id > kMaxExtendedId) {
    return invalid("CAN filter: id " + hex(filter.id) + " exceeds 0x1FFFFFFF");
  }
  if (filter.mask > kMaxExtendedId) {
    return invalid("CAN filter: mask " + hex(filter.mask) + " exceeds 0x1FFFFFFF");
  }
  if (filter.format == FilterFormat::kStandard && filter.id > kMaxStandardId) {
    return invalid("CAN filter: id " + hex(filter.id) + " exceeds 0x7FF for standard frames");
  }
  return true;
}

Result<bool> validate_filters(std::span<const CanFilter> filters) {
  if (filters.size() > kMaxFilters) {
    return Error{ErrorCode::kInvalidArgument, "CAN filters: " + std::to_string(filters.size()) +
                                                  " given, at most " + std::to_string(kMaxFilters) +
                                                  " allowed"};
  }
  for (std::size_t i = 0; i < filters.size(); ++i) {
    if (auto valid = validate(filters[i]); !valid) {
      Error error = valid.error();
      error.message = "filters[" + std::to_string(i) + "]: " + error.message;
      return error;
    }
  }
  return true;
}

bool matches(const CanFilter& filter, const CanFrame& frame) {
  // The same arithmetic as the kernel (net/can/af_can.c): the filter's id and mask gain the EFF
  // flag when the format is fixed, a standard-only mask is cut to 11 bits, and a frame matches
  // when its flagged identifier agrees with the filter's id on every mask bit.
  std::uint32_t id = filter.id | (filter.format == FilterFormat::kExtended ? kEffFlag : 0U);
  std::uint32_t mask = filter.mask | (filter.format != FilterFormat::kAny ? kEffFlag : 0U);
  if (filter.format == FilterFormat::kStandard) mask &= kMaxStandardId | kEffFlag | kRtrFlag;
  return (kernel_id(frame) & mask) == (id & mask);
}

bool matches_any(std::span<const CanFilter> filters, const CanFrame& frame) {
  for (const CanFilter& filter : filters) {
    if (matches(filter, frame)) return true;
  }
  return false;
}

}  // namespace react::can
