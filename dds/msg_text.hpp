// Human-readable text of mapunc messages (for `mapunc topic echo`): YAML-like,
// one field per line; long sequences are shown by their ends and size, and
// byte payloads only by size and first bytes.
#pragma once

#include <string>

#include "dds/msg_types.hpp"

namespace mapunc::dds {

/// "OK", "DEGRADED" or "ERROR".
const char* HealthStateName(msg::HealthState s);

std::string ToText(const msg::CameraRig& m);
std::string ToText(const msg::CameraImage& m);
std::string ToText(const msg::EgoState& m);
std::string ToText(const msg::TrackedObjects& m);
std::string ToText(const msg::ProbVectorMap& m);
std::string ToText(const msg::PredictedTrajectories& m);
std::string ToText(const msg::ServiceHealth& m);

}  // namespace mapunc::dds
