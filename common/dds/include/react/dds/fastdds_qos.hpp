#pragma once

// TopicQos -> Fast DDS QoS, for code that creates Fast DDS entities itself (tools, tests that
// must write what react::dds::Publisher would refuse). Includes Fast DDS headers.

#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>

#include "react/dds/topics.hpp"

namespace react::dds {

eprosima::fastdds::dds::DataWriterQos writer_qos(const TopicQos& topic);
eprosima::fastdds::dds::DataReaderQos reader_qos(const TopicQos& topic);

}  // namespace react::dds
