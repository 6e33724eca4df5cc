#include "tools/topic_list.hpp"

#include <sstream>

#include "dds/topic_registry.hpp"

namespace mapunc::tools {

std::vector<std::string> SplitTopicList(const std::string& list) {
  std::vector<std::string> out;
  if (list == "all") {
    for (const auto& t : dds::AllTopics()) out.push_back(t.name);
    return out;
  }
  std::stringstream ss(list);
  for (std::string t; std::getline(ss, t, ',');) {
    if (!t.empty() && t[0] == '/') t.erase(0, 1);
    if (!t.empty()) out.push_back(t);
  }
  return out;
}

}  // namespace mapunc::tools
