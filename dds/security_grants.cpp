#include "dds/security_grants.hpp"

#include <set>
#include <stdexcept>

#include "dds/topic_registry.hpp"

namespace mapunc::dds {
namespace {

// Topics of the registry whose QoS role is one of `roles`, in registry order.
std::vector<std::string> TopicsWithRoles(const std::set<std::string>& roles) {
  std::vector<std::string> out;
  for (const auto& t : AllTopics())
    if (roles.count(t.qos_profile)) out.push_back(t.name);
  return out;
}

std::vector<std::string> AllTopicNames() {
  std::vector<std::string> out;
  for (const auto& t : AllTopics()) out.push_back(t.name);
  return out;
}

}  // namespace

SecurityGrant GrantFor(const std::string& identity) {
  SecurityGrant g;
  g.identity = identity;
  // Roles, not names: the registry maps roles to topics (six cameras share one).
  const std::string health = FindTopic(kHealthTopic).qos_profile;
  if (identity == "bridge") {
    g.publish = TopicsWithRoles({FindTopic(CameraImageTopic("CAM_FRONT")).qos_profile,
                                 FindTopic(kCameraRigTopic).qos_profile,
                                 FindTopic(kEgoStateTopic).qos_profile,
                                 FindTopic(kTracksTopic).qos_profile, health});
    // Lockstep replay waits for one of the downstream answers.
    g.subscribe = TopicsWithRoles(
        {FindTopic(kMapTopic).qos_profile, FindTopic(kPredictionsTopic).qos_profile});
  } else if (identity == "mapper") {
    // Tracks: their boxes are masked (mapper.bev.object_mask).
    g.subscribe = TopicsWithRoles({FindTopic(CameraImageTopic("CAM_FRONT")).qos_profile,
                                   FindTopic(kCameraRigTopic).qos_profile,
                                   FindTopic(kEgoStateTopic).qos_profile,
                                   FindTopic(kTracksTopic).qos_profile});
    g.publish = TopicsWithRoles({FindTopic(kMapTopic).qos_profile, health});
  } else if (identity == "predictor") {
    g.subscribe =
        TopicsWithRoles({FindTopic(kMapTopic).qos_profile, FindTopic(kTracksTopic).qos_profile,
                         FindTopic(kEgoStateTopic).qos_profile});
    g.publish = TopicsWithRoles({FindTopic(kPredictionsTopic).qos_profile, health});
  } else if (identity == kObserverIdentity) {
    g.subscribe = AllTopicNames();
  } else {
    throw std::invalid_argument("unknown security identity '" + identity +
                                "' (known: bridge, mapper, predictor, observer)");
  }
  return g;
}

std::string SubjectName(const std::string& identity) {
  return "CN=mapunc-" + identity + ",O=mapunc";
}

std::string OpensslSubject(const std::string& identity) {
  return "/O=mapunc/CN=mapunc-" + identity;
}

}  // namespace mapunc::dds
