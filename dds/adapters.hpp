// The only place core types (common/) and IDL types (mapunc::msg) meet.
//
// FromMsg checks every incoming field: NaN/inf, values outside their domain
// (probabilities, scales, sizes), sequences beyond the IDL bounds, the frame
// the message claims. A failure names the field ("elements[3].vertices[7].b_x_m:
// is NaN"); services count such messages and skip them. ToMsg checks the same
// bounds on the way out, since the generated types would otherwise silently
// truncate strings and overfill sequences.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "common/agent_types.hpp"
#include "common/camera_model.hpp"
#include "common/map_types.hpp"
#include "dds/msg_types.hpp"

namespace mapunc::dds {

/// Result of a conversion. `error` names the offending field.
class [[nodiscard]] Status {
 public:
  static Status Ok() { return Status(); }
  static Status Error(std::string field, const std::string& what) {
    Status s;
    s.error_ = std::move(field) + ": " + what;
    return s;
  }
  bool ok() const { return error_.empty(); }
  explicit operator bool() const { return ok(); }
  const std::string& error() const { return error_; }

 private:
  std::string error_;
};

// Bounds of the IDL contracts (idl/mapunc_*.idl); keep in step with them.
constexpr size_t kMaxInputStamps = 16;
constexpr size_t kMaxIdLength = 32;  // frame_id, producer, camera_id, service, class names
constexpr size_t kMaxCameras = 12;
constexpr size_t kMaxImageBytes = 4320000;
constexpr size_t kMaxEncodingLength = 16;
constexpr size_t kMaxObjects = 1024;
constexpr size_t kMaxMapClasses = 8;
constexpr size_t kMaxMapElements = 256;
constexpr size_t kMaxElementVertices = 100;
constexpr size_t kMaxAgents = 1024;
constexpr size_t kMaxModes = 10;
constexpr size_t kMaxTrajectoryPoints = 80;
constexpr size_t kMaxHealthInputs = 16;
constexpr size_t kMaxHealthTopicLength = 64;
constexpr size_t kMaxRejectionReasons = 16;
constexpr size_t kMaxLastErrorLength = 256;
// No coordinate (m), speed, acceleration or Laplace scale the contracts carry
// is larger in magnitude (a map frame's northings are < 1e7 m); larger
// finite values are refused like NaN.
constexpr double kMaxMagnitude = 1e7;

// A header stamp outside [0, kMaxStampNs] (before 1970, or after 2100-01-01)
// is no time a drive was recorded or replayed at: refused like NaN. Jumps
// within the range are judged by the stream's stamp guard, not here.
constexpr int64_t kMaxStampNs = 4'102'444'800'000'000'000LL;

// A camera's focal lengths lie within [size / kMaxFocalRatio, size *
// kMaxFocalRatio] of its larger image side (fields of view of ~1 to ~179
// degrees) and its principal point within the image.
constexpr double kMaxFocalRatio = 100.0;

// Frames the contracts promise (header.frame_id).
inline const char* const kEgoFrame = "ego";
inline const char* const kGlobalFrame = "global";

/// Probabilities of one element (or the modes of one agent) must sum to 1
/// within this tolerance.
constexpr double kProbabilitySumTolerance = 1e-2;

// --- Probabilistic vector map ----------------------------------------------
/// `valid` = false marks a map made without enough input (see health).
Status ToMsg(const VectorMap& map, bool valid, msg::ProbVectorMap* out);
/// Class probabilities are mapped by class name, so a producer may list the
/// contract's classes in any order; unknown class names are rejected.
/// `valid` (may be null) receives the message's validity flag.
Status FromMsg(const msg::ProbVectorMap& in, VectorMap* out, bool* valid = nullptr);

// --- Cameras -----------------------------------------------------------------
Status ToMsg(const CameraCalibration& cam, msg::CameraCalibration* out);
Status FromMsg(const msg::CameraCalibration& in, CameraCalibration* out);
/// The whole rig in one message (frame "ego"), at `stamp_ns`.
Status ToMsg(const std::vector<CameraCalibration>& rig, int64_t stamp_ns, msg::CameraRig* out);
/// Rejects duplicate camera ids.
Status FromMsg(const msg::CameraRig& in, std::vector<CameraCalibration>* out);

// --- Ego state and tracks ------------------------------------------------------
Status ToMsg(const EgoState& ego, msg::EgoState* out);
Status FromMsg(const msg::EgoState& in, EgoState* out);
Status ToMsg(const TrackedObjects& tracks, msg::TrackedObjects* out);
Status FromMsg(const msg::TrackedObjects& in, TrackedObjects* out);

// --- Predictions ---------------------------------------------------------------
/// header.input_stamps_ns = [map_stamp_ns, tracks_stamp_ns]; map_used is
/// map_stamp_ns != 0; `map_uncertainty_used` says whether the map's scales b
/// went into the prediction.
Status ToMsg(const PredictionSet& set, bool map_uncertainty_used, msg::PredictedTrajectories* out);
Status FromMsg(const msg::PredictedTrajectories& in, PredictionSet* out);

// --- Enumerations ----------------------------------------------------------------
msg::ObjectClass ToMsg(AgentClass c);
AgentClass FromMsg(msg::ObjectClass c);

}  // namespace mapunc::dds
