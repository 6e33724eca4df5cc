#include "dds/topic_naming.hpp"

#include <stdexcept>

namespace mapunc::dds {

TopicNaming ParseTopicNaming(const std::string& text, const std::string& origin) {
  if (text == "native") return TopicNaming::kNative;
  if (text == "ros2") return TopicNaming::kRos2;
  throw std::invalid_argument(origin + ": DDS naming '" + text + "' is not one of native, ros2");
}

const char* TopicNamingName(TopicNaming naming) {
  return naming == TopicNaming::kRos2 ? "ros2" : "native";
}

std::string WireTopicName(const std::string& registry_name, TopicNaming naming) {
  return naming == TopicNaming::kRos2 ? "rt/" + registry_name : registry_name;
}

std::string WireTypeName(const std::string& registry_type, TopicNaming naming) {
  if (naming == TopicNaming::kNative) return registry_type;
  static const std::string kMsg = "::msg::";
  const size_t at = registry_type.rfind(kMsg);
  if (at == std::string::npos || at + kMsg.size() >= registry_type.size())
    throw std::invalid_argument("type '" + registry_type + "' is not <module>::msg::<Type>");
  return registry_type.substr(0, at + kMsg.size()) +
         "dds_::" + registry_type.substr(at + kMsg.size()) + "_";
}

}  // namespace mapunc::dds
