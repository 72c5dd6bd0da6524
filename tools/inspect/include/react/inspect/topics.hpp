#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <tuple>

#include "react/dds/topics.hpp"

// The react topics react_inspect can echo and measure, by their DDS names.
namespace react::inspect {

using dds::AllTopics;

// Calls `visitor.template operator()<Topic>()` for the topic named `name` (e.g.
// "react/robot_state") and returns true, or returns false if no react topic has that name.
template <class Visitor>
bool visit_topic(std::string_view name, Visitor&& visitor) {
  return [&]<class... Topic>(std::tuple<Topic...>*) {
    return ((Topic::kName == name ? (visitor.template operator()<Topic>(), true) : false) || ...);
  }(static_cast<AllTopics*>(nullptr));
}

// "react/formation, react/trajectory, ...": for the error about an unknown topic.
std::string topic_names();

// Whether `name` names a react topic that is keyed by robot id.
bool is_keyed_topic(std::string_view name);

// The IDL type name of the react topic `name` ("react::msg::RobotState"), or nothing if `name`
// is not a react topic.
std::optional<std::string_view> react_type_name(std::string_view name);

}  // namespace react::inspect
