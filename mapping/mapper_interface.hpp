// The mapper contract: a time-synchronised six-camera set in, a probabilistic
// vectorized map (Laplace mu, b per vertex and axis, class probabilities) out.
//
// Backends implement MapperInterface; callers obtain one from CreateMapper()
// with options parsed from the `mapper:` section of configs/mapper.yaml:
//
//   auto cfg = mapunc::ConfigReader::FromFile("configs/mapper.yaml");
//   auto opts = mapunc::mapping::ParseMapperOptions(cfg.Child("mapper"));
//   auto mapper = mapunc::mapping::CreateMapper(opts);
//   mapunc::mapping::CameraSet set = ...;   // cameras + ego pose
//   mapunc::VectorMap map;
//   mapunc::mapping::MapReport report;
//   if (!mapper->Map(set, &map, &report)) { /* no camera usable; map invalid */ }
//
// The output map is in the ego frame at set.stamp_ns (x forward, y left),
// covers options.range_x_m x options.range_y_m centred on the ego, and each
// element has options.num_vertices evenly spaced, ordered vertices. A mapper
// keeps streaming memory between calls (previous map warped by ego motion);
// call Reset() at a scene cut or whenever the ego pose jumps.
#pragma once

#include <cstdint>
#include <memory>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "common/agent_types.hpp"
#include "common/camera_model.hpp"
#include "common/geometry.hpp"
#include "common/map_types.hpp"
#include "mapping/body_tilt.hpp"
#include "mapping/mapper_options.hpp"

namespace mapunc::mapping {

/// One camera's image of the set. Give either a decoded image or the encoded
/// JPEG bytes; when both are set the decoded image is used. Decoding JPEG
/// inside the mapper lets it decode at the reduced scale it works at
/// (options.bev.decode_reduction), which is much faster than a full decode.
struct CameraFrame {
  CameraCalibration calibration;
  cv::Mat image;              // BGR (CV_8UC3) or gray (CV_8UC1), calibration size or an
                              // integer reduction of it (1/2, 1/4, 1/8)
  std::vector<uint8_t> jpeg;  // encoded JPEG, used when `image` is empty
  int64_t stamp_ns = 0;       // exposure time
  // Ego pose (global) at this camera's exposure. When set, the mapper
  // compensates the ego motion between the exposure and CameraSet::stamp_ns
  // (the six cameras of a set are exposed up to ~45 ms apart).
  bool has_ego_pose = false;
  Pose2 ego_pose;
};

/// A time-synchronised camera set. Any subset of the rig is allowed; cameras
/// absent from the set leave their part of the range unobserved (high b).
struct CameraSet {
  std::vector<CameraFrame> cameras;
  Pose2 ego_pose;  // ego in the global frame at stamp_ns
  // False when no ego pose is known near stamp_ns (ego_pose is then a stale
  // guess): a memory over frames cannot follow the ego and starts over.
  bool has_ego_pose = true;
  int64_t stamp_ns = 0;  // the map's stamp (e.g. the reference camera's)
  // Objects tracked near stamp_ns (global frame: position, yaw, box size), e.g.
  // from the tracks topic or a recorded drive's annotations. With
  // bev.object_mask on, the image regions their boxes cover are not taken for
  // ground (a parked car's or a bus's edges make no lines). Empty: no mask.
  std::vector<AgentState> tracked_objects;
  // The body's tilt against the road at stamp_ns, from the ego pose
  // (body_tilt.hpp); with bev.pose_tilt_window_s > 0 the BEV is sampled as
  // the cameras saw the road through it. None: not known, the rig is taken at
  // rest and its whole pose prior counts in b.
  std::optional<BodyTiltAngles> body_tilt;
};

/// What one Map() call did, for health reporting and the benchmark.
struct MapReport {
  int cameras_given = 0;
  int cameras_used = 0;                       // decoded and projected
  int cameras_rejected = 0;                   // corrupt/undecodable image or size mismatch: skipped
  std::vector<std::string> rejected_reasons;  // one line per rejected camera, with its channel
  double observed_fraction = 0.0;             // share of BEV cells seen by at least one camera
  int objects_masked = 0;                     // tracked objects whose boxes were masked
  double body_pitch_rad = 0.0;                // the body's rotation found and undone (0: none)
  double body_roll_rad = 0.0;
  // Per-stage wall time of this call, milliseconds.
  double decode_ms = 0.0;
  double bev_ms = 0.0;
  double extract_ms = 0.0;
  double vectorize_ms = 0.0;
  double fuse_ms = 0.0;
  double total_ms = 0.0;
};

class MapperInterface {
 public:
  virtual ~MapperInterface() = default;

  /// Maps one camera set into `map` (cleared first; stamp, ego pose, range,
  /// producer and input_stamps_ns = stamps of the cameras used are filled).
  /// Returns false when no camera of the set could be used: the map then
  /// holds no elements and the caller should mark it invalid. Never throws
  /// on bad input; rejected cameras are listed in `report`.
  [[nodiscard]] virtual bool Map(const CameraSet& set, VectorMap* map, MapReport* report) = 0;

  /// Forgets the streaming memory (scene change, relocalisation).
  virtual void Reset() = 0;

  /// Backend name, written to VectorMap::producer.
  virtual std::string Name() const = 0;
};

/// Creates the backend options.backend names ("geometric").
/// Throws std::invalid_argument for an unknown backend (startup only).
std::unique_ptr<MapperInterface> CreateMapper(const MapperOptions& options);

}  // namespace mapunc::mapping
