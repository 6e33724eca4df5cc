// Pieces of `mapunc topic` beyond list/hz/echo: `info` (what a topic is and who publishes it
// now), `bw` (bytes per second), and the helpers echo uses to print one field of a sample.
#pragma once

#include <string>

#include "common/args.hpp"
#include "dds/dds_options.hpp"

namespace mapunc::tools {

/// A topic as the user typed it: "/mapunc/map" is "mapunc/map" (ROS 2 users write the slash).
std::string NormalizeTopic(const std::string& topic);

/// The subtree at `field` ("header.stamp_ns", "elements.0.score") of a YAML document, as YAML.
/// Throws ArgError naming the missing part and the fields that do exist there.
std::string SelectYamlField(const std::string& yaml, const std::string& field);

int RunTopicInfo(const std::string& topic, const Args& args, const dds::DdsOptions& options);
int RunTopicBw(const std::string& topic, const Args& args, const dds::DdsOptions& options);

}  // namespace mapunc::tools
