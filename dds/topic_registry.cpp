#include "dds/topic_registry.hpp"

#include <stdexcept>

#include "common/camera_model.hpp"

namespace mapunc::dds {

std::string CameraImageTopic(const std::string& channel) {
  return "mapunc/camera/" + channel + "/image";
}

const std::vector<TopicInfo>& AllTopics() {
  static const std::vector<TopicInfo> topics = [] {
    std::vector<TopicInfo> t;
    for (const char* ch : kCameraChannels)
      t.push_back({CameraImageTopic(ch), "mapunc::msg::CameraImage", 12.0, "camera_image"});
    t.push_back({kCameraRigTopic, "mapunc::msg::CameraRig", 0.0, "calibration"});
    t.push_back({kEgoStateTopic, "mapunc::msg::EgoState", 10.0, "ego_state"});
    t.push_back({kTracksTopic, "mapunc::msg::TrackedObjects", 10.0, "tracks"});
    t.push_back({kMapTopic, "mapunc::msg::ProbVectorMap", 10.0, "map"});
    t.push_back({kPredictionsTopic, "mapunc::msg::PredictedTrajectories", 10.0, "predictions"});
    t.push_back({kHealthTopic, "mapunc::msg::ServiceHealth", 1.0, "health"});
    return t;
  }();
  return topics;
}

const TopicInfo& FindTopic(const std::string& name) {
  for (const auto& t : AllTopics())
    if (t.name == name) return t;
  throw std::out_of_range("topic '" + name + "' is not in the topic registry");
}

}  // namespace mapunc::dds
