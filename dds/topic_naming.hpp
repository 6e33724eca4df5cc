// How registry names appear on the wire. `native`: as registered
// ("mapunc/map", "mapunc::msg::ProbVectorMap"). `ros2`: as a ROS 2 node
// (rmw_fastrtps, rmw_cyclonedds) names them, so it can subscribe without
// glue: topics get the "rt/" prefix ROS 2 gives every topic, types the
// "<pkg>::msg::dds_::<Type>_" name rosidl generates for the ros2/mapunc_msgs
// package (whose package name is "mapunc" for exactly this reason).
#pragma once

#include <string>

namespace mapunc::dds {

enum class TopicNaming { kNative, kRos2 };

/// "native" or "ros2"; std::invalid_argument naming `origin` and the value otherwise.
TopicNaming ParseTopicNaming(const std::string& text, const std::string& origin);
const char* TopicNamingName(TopicNaming naming);

/// "mapunc/map" -> "rt/mapunc/map" under ros2; unchanged under native.
std::string WireTopicName(const std::string& registry_name, TopicNaming naming);
/// "mapunc::msg::ProbVectorMap" -> "mapunc::msg::dds_::ProbVectorMap_" under
/// ros2; unchanged under native. The name must be "<module>::msg::<Type>".
std::string WireTypeName(const std::string& registry_type, TopicNaming naming);

}  // namespace mapunc::dds
