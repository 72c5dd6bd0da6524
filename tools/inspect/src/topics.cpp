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

}  // namespace react::inspect
