#pragma once

// Internal: the content filter factory behind RobotFilter (react/dds/robot_filter.hpp).

#include <fastdds/dds/topic/IContentFilter.hpp>
#include <fastdds/dds/topic/IContentFilterFactory.hpp>
#include <map>
#include <mutex>
#include <optional>

#include "react/dds/robot_filter.hpp"

namespace react::dds {

namespace fdds = eprosima::fastdds::dds;

// The leading members every filtered type starts with (robot_id, seq, stamp_ns), read from a
// serialized payload without deserialising the rest; nullopt if the payload is not
// XCDR1/XCDR2 (either endianness) or too short.
struct RobotSampleHead {
  RobotId robot_id = 0;
  TimeNs stamp = 0;
};
std::optional<RobotSampleHead> read_sample_head(
    const eprosima::fastrtps::rtps::SerializedPayload_t& payload);

// Fast DDS's filter interfaces have no virtual destructors; these classes are final and are
// deleted as themselves (RobotFilterFactory::delete_content_filter).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wnon-virtual-dtor"

// One reader's filter instance.
class RobotContentFilter final : public fdds::IContentFilter {
 public:
  explicit RobotContentFilter(RobotFilter filter) : filter_(filter) {}
  void set(RobotFilter filter);
  // Samples it cannot read pass (the subscriber validates every sample anyway).
  bool evaluate(const SerializedPayload& payload, const FilterSampleInfo& info,
                const GUID_t& reader) const override;

 private:
  mutable std::mutex mutex_;
  RobotFilter filter_;
  mutable std::map<RobotId, TimeNs> last_passed_;
};

class RobotFilterFactory final : public fdds::IContentFilterFactory {
 public:
  ReturnCode_t create_content_filter(const char* filter_class_name, const char* type_name,
                                     const fdds::TopicDataType* data_type,
                                     const char* filter_expression,
                                     const ParameterSeq& filter_parameters,
                                     fdds::IContentFilter*& filter_instance) override;
  ReturnCode_t delete_content_filter(const char* filter_class_name,
                                     fdds::IContentFilter* filter_instance) override;
};

#pragma GCC diagnostic pop

}  // namespace react::dds
