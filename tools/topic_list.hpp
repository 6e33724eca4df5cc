// The --topics argument of `mapunc record` and `mapunc bag play`: a
// comma-separated list of topic names, or `all`.
#pragma once

#include <string>
#include <vector>

namespace mapunc::tools {

/// Names in `list` (empty items dropped; a leading '/' as ROS tools print
/// names is removed); `all` expands to every registered topic.
std::vector<std::string> SplitTopicList(const std::string& list);

}  // namespace mapunc::tools
