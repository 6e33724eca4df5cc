// Every topic mapunc publishes, listed once: name, IDL type, nominal rate and
// the QoS profile (Fast DDS XML) its writers and readers use.
#pragma once

#include <string>
#include <vector>

namespace mapunc::dds {

struct TopicInfo {
  std::string name;         // DDS topic name
  std::string type_name;    // registered IDL type (scoped name)
  double nominal_rate_hz;   // 0: event-driven (published once or on change)
  std::string qos_profile;  // role; XML profiles "<role>_writer" / "<role>_reader"
};

/// All registered topics (one per camera channel for images).
const std::vector<TopicInfo>& AllTopics();
/// Looks a topic up by name; throws std::out_of_range naming it when absent.
const TopicInfo& FindTopic(const std::string& name);

// Names of the registered topics.
std::string CameraImageTopic(const std::string& channel);  // "mapunc/camera/<CH>/image"
inline const char* const kCameraRigTopic = "mapunc/camera_rig";
inline const char* const kEgoStateTopic = "mapunc/ego_state";
inline const char* const kTracksTopic = "mapunc/tracks";
inline const char* const kMapTopic = "mapunc/map";
inline const char* const kPredictionsTopic = "mapunc/predictions";
inline const char* const kHealthTopic = "mapunc/health";

}  // namespace mapunc::dds
