#include "react/inspect/topics.hpp"

namespace react::inspect {

std::string topic_names() {
  return [&]<class... Topic>(std::tuple<Topic...>*) {
    std::string names;
    ((names += (names.empty() ? "" : ", ") + std::string(Topic::kName)), ...);
    return names;
  }(static_cast<AllTopics*>(nullptr));
}

bool is_keyed_topic(std::string_view name) {
  bool keyed = false;
  visit_topic(name, [&]<class Topic>() { keyed = Topic::kKeyed; });
  return keyed;
}

std::optional<std::string_view> react_type_name(std::string_view name) {
  std::optional<std::string_view> type;
  visit_topic(name, [&]<class Topic>() { type = Topic::kTypeName; });
  return type;
}

}  // namespace react::inspect
