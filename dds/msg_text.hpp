// Mapunc messages as YAML documents (for `mapunc topic echo`): one field per IDL field, valid
// YAML (yaml-cpp's emitter quotes what needs it); a sequence longer than 8 is shown as
// {size, first: its first 3, last}, and byte payloads only by size and first bytes.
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
