// The QoS a topic's writers offer (its role's "<role>_writer" XML profile),
// written down for recordings: as the rosbag2 `offered_qos_profiles` YAML
// (Humble's integer enums) and as one readable line.
#pragma once

#include <string>

#include "dds/participant.hpp"
#include "dds/topic_registry.hpp"

namespace mapunc::dds {

struct OfferedQos {
  std::string role;     // the topic's QoS role, e.g. "map"
  std::string yaml;     // rosbag2 offered_qos_profiles: a list with one profile
  std::string summary;  // e.g. "reliable transient_local keep_last(1) deadline 0.25 s"
};

/// The writer QoS of `topic` from the participant's loaded profiles; throws
/// DdsError naming the profile when it is missing.
OfferedQos DescribeOfferedQos(Participant& participant, const TopicInfo& topic);

}  // namespace mapunc::dds
