#include "robot_filter.hpp"

#include <charconv>
#include <cstring>
#include <string_view>

namespace react::dds {
namespace {

using eprosima::fastrtps::types::ReturnCode_t;

template <class T>
T read_scalar(const unsigned char* at, bool little_endian) {
  unsigned char bytes[sizeof(T)];
  std::memcpy(bytes, at, sizeof(T));
  const bool host_little = std::endian::native == std::endian::little;
  if (little_endian != host_little) {
    for (std::size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(bytes[i], bytes[sizeof(T) - 1 - i]);
  }
  T value;
  std::memcpy(&value, bytes, sizeof(T));
  return value;
}

template <class T>
bool parse_integer(const char* text, T& out) {
  if (text == nullptr) return false;
  const std::string_view s(text);
  const auto [end, error] = std::from_chars(s.data(), s.data() + s.size(), out);
  return error == std::errc() && end == s.data() + s.size();
}

}  // namespace

// The encapsulation header (2 bytes kind, 2 bytes options), then the body: robot_id (uint32),
// seq (uint64), stamp_ns (int64). XCDR1 aligns 8-byte members to 8 within the body (seq at 8,
// stamp at 16), XCDR2 to 4 (seq at 4, stamp at 12).
std::optional<RobotSampleHead> read_sample_head(
    const eprosima::fastrtps::rtps::SerializedPayload_t& payload) {
  constexpr std::size_t kHeader = 4;
  if (payload.data == nullptr || payload.length < kHeader) return std::nullopt;
  const unsigned char* data = payload.data;
  if (data[0] != 0x00) return std::nullopt;
  std::size_t stamp_offset = 0;
  bool little_endian = false;
  switch (data[1]) {
    case 0x00:  // CDR_BE
    case 0x01:  // CDR_LE
      stamp_offset = 16;
      little_endian = data[1] == 0x01;
      break;
    case 0x06:  // PLAIN_CDR2_BE
    case 0x07:  // PLAIN_CDR2_LE
      stamp_offset = 12;
      little_endian = data[1] == 0x07;
      break;
    default:
      return std::nullopt;
  }
  if (payload.length < kHeader + stamp_offset + 8) return std::nullopt;
  RobotSampleHead head;
  head.robot_id = read_scalar<std::uint32_t>(data + kHeader, little_endian);
  head.stamp = read_scalar<std::int64_t>(data + kHeader + stamp_offset, little_endian);
  return head;
}

void RobotContentFilter::set(RobotFilter filter) {
  std::lock_guard lock(mutex_);
  filter_ = filter;
  last_passed_.clear();
}

bool RobotContentFilter::evaluate(const SerializedPayload& payload, const FilterSampleInfo&,
                                  const GUID_t&) const {
  const std::optional<RobotSampleHead> head = read_sample_head(payload);
  if (!head) return true;
  std::lock_guard lock(mutex_);
  if (head->robot_id == filter_.robot && filter_.robot != 0) return true;
  if (filter_.others_period < 0) return false;
  if (filter_.others_period == 0) return true;
  const auto [it, first] = last_passed_.try_emplace(head->robot_id, head->stamp);
  if (first) return true;
  // The same sample again (evaluated by the writer and then the reader) passes again.
  if (head->stamp == it->second) return true;
  if (head->stamp - it->second < filter_.others_period) return false;
  it->second = head->stamp;
  return true;
}

ReturnCode_t RobotFilterFactory::create_content_filter(const char*, const char*,
                                                       const fdds::TopicDataType*,
                                                       const char* filter_expression,
                                                       const ParameterSeq& parameters,
                                                       fdds::IContentFilter*& filter_instance) {
  if (filter_expression != nullptr &&
      std::string_view(filter_expression) != std::string_view(kRobotFilterExpression)) {
    return ReturnCode_t::RETCODE_BAD_PARAMETER;
  }
  RobotFilter filter;
  if (parameters.length() != 2 || !parse_integer(parameters[0], filter.robot) ||
      !parse_integer(parameters[1], filter.others_period)) {
    return ReturnCode_t::RETCODE_BAD_PARAMETER;
  }
  if (filter_instance == nullptr) {
    filter_instance = new RobotContentFilter(filter);
  } else {
    static_cast<RobotContentFilter*>(filter_instance)->set(filter);
  }
  return ReturnCode_t::RETCODE_OK;
}

ReturnCode_t RobotFilterFactory::delete_content_filter(const char*,
                                                       fdds::IContentFilter* filter_instance) {
  delete static_cast<RobotContentFilter*>(filter_instance);
  return ReturnCode_t::RETCODE_OK;
}

}  // namespace react::dds
