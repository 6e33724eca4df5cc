// Reader of a recorded drive in the nuScenes v1.0 layout (real or generated).
//
// Load() reads the 13 JSON tables under <dataroot>/<version>/, resolves every
// token the replay needs and indexes the drive per scene:
//   * keyframe samples (2 Hz) in order, with their 3D box annotations;
//   * every camera sample_data (keyframes and sweeps), in timestamp order, with
//     the absolute image path, calibration and ego pose;
//   * the dense ego poses of the scene (all sensors), for interpolation.
// Non-camera sample_data (lidar, radar in real nuScenes) contribute only their
// ego poses. Tables are µs (nuScenes); helpers take ns (the project's unit).
//
// Errors: a missing table, malformed JSON, a field of the wrong type or a
// dangling token throws DriveError naming the file and what is wrong (startup
// only). Image files are NOT opened here: a missing or corrupt image is the
// replay's business (reported, counted, skipped).
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <vector>

#include "common/agent_types.hpp"
#include "common/camera_model.hpp"
#include "common/geometry.hpp"

namespace mapunc::drive {

class DriveError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Maps a nuScenes category name to the agent class the services use:
/// vehicle.bicycle / vehicle.motorcycle -> cyclist, other vehicle.* -> vehicle,
/// human.pedestrian.* -> pedestrian, everything else -> other.
AgentClass AgentClassOfCategory(const std::string& category_name);

/// "day", "night" or "rain", from the words of a scene description
/// (case-insensitive; "night" wins over "rain" when both appear).
std::string ConditionOfDescription(const std::string& description);

/// One camera image record (a camera row of sample_data).
struct CameraFrame {
  std::string token;
  std::string sample_token;
  std::string channel;       // "CAM_FRONT", ...
  int camera_index = -1;     // index into kCameraChannels (common/camera_model.hpp)
  std::string filename;      // as in the table, relative to the dataroot
  std::string image_path;    // absolute path
  std::string fileformat;    // "jpg" (nuScenes), "png" allowed
  int64_t timestamp_us = 0;  // exposure time as recorded (µs)
  bool is_key_frame = false;
  int width = 0;
  int height = 0;
  CameraCalibration calibration;  // intrinsics + sensor_to_ego of this frame
  Pose3 ego_pose;                 // ego in the global frame at this frame's ego_pose record

  int64_t stamp_ns() const { return timestamp_us * 1000; }
};

/// One 3D box annotation of a keyframe sample.
struct Annotation {
  std::string token;
  std::string sample_token;
  std::string instance_token;
  uint32_t instance_id = 0;  // stable small id (>= 1) per instance within the drive
  std::string category;      // e.g. "vehicle.car"
  AgentClass cls = AgentClass::kOther;
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();  // box centre, global frame
  Eigen::Vector3d size_wlh = Eigen::Vector3d::Zero();     // nuScenes order: width, length, height
  Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();  // box heading, global frame
  std::string visibility;    // visibility level, e.g. "v80-100" ("" when not given)
  int64_t timestamp_us = 0;  // of its sample

  double yaw() const { return YawOf(rotation); }
  double length_m() const { return size_wlh.y(); }
  double width_m() const { return size_wlh.x(); }
  double height_m() const { return size_wlh.z(); }
};

/// A keyframe sample (2 Hz) and its annotations.
struct Sample {
  std::string token;
  int64_t timestamp_us = 0;
  std::vector<Annotation> annotations;

  int64_t stamp_ns() const { return timestamp_us * 1000; }
};

/// An ego pose record (all sensors' records, deduplicated by timestamp).
struct EgoPoseRecord {
  int64_t timestamp_us = 0;
  Pose3 pose;
};

/// For one time, the nearest frame of each camera (index into
/// SceneInfo::camera_frames, or -1 when that camera has no frame close enough).
// A camera set's frame indices before any frame is found.
inline std::array<int, kNumCameras> MissingFrames() {
  std::array<int, kNumCameras> a;
  a.fill(-1);
  return a;
}

struct CameraSet {
  int64_t stamp_ns = 0;                                        // the requested time
  std::array<int, kNumCameras> frame_index = MissingFrames();  // in kCameraChannels order
  int Count() const;
};

struct SceneInfo {
  std::string token;
  std::string name;  // e.g. "scene-0061"
  std::string description;
  std::string log_token;
  std::string location;                    // log.location, names maps/expansion/<location>.json
  std::string condition;                   // "day", "night" or "rain" (ConditionOfDescription)
  std::vector<Sample> samples;             // keyframes, first..last in order
  std::vector<CameraFrame> camera_frames;  // all cameras, ascending timestamp (ties: channel order)
  std::vector<EgoPoseRecord> ego_poses;    // ascending timestamp
  std::array<CameraCalibration, kNumCameras>
      rig;  // first calibration of each channel (kCameraChannels order)
  std::array<bool, kNumCameras> has_camera{};  // channel present in this scene
  std::array<std::vector<int>, kNumCameras>
      camera_frame_indices;  // per channel: indices into camera_frames

  /// First and last time of the scene: min/max over samples and camera frames.
  int64_t start_ns() const;
  int64_t end_ns() const;
  double duration_s() const { return 1e-9 * static_cast<double>(end_ns() - start_ns()); }

  /// Ego pose at any time: translation linear, rotation slerp between the two
  /// bracketing ego pose records; clamped to the first / last record outside.
  Pose3 EgoPoseAt(int64_t t_ns) const;
  /// For each camera the frame nearest to t_ns, if within max_offset_ns.
  CameraSet NearestCameraSet(int64_t t_ns, int64_t max_offset_ns = 50'000'000) const;
  /// Indices into camera_frames of one channel, ascending time.
  const std::vector<int>& FramesOfCamera(int camera_index) const {
    return camera_frame_indices[camera_index];
  }
};

class NuScenesDrive {
 public:
  /// Loads <dataroot>/<version>/*.json (version e.g. "v1.0-mini"). Throws DriveError.
  static NuScenesDrive Load(const std::string& dataroot, const std::string& version);

  const std::string& dataroot() const { return dataroot_; }  // absolute
  const std::string& version() const { return version_; }
  const std::vector<SceneInfo>& scenes() const { return scenes_; }
  /// The scene with this name, or nullptr.
  const SceneInfo* FindScene(const std::string& name) const;
  /// The scenes a command was asked for: all in table order when `names` is empty, else the
  /// named ones in the given order (a name given twice counts once). Throws DriveError
  /// naming an unknown scene and the scenes there are.
  std::vector<const SceneInfo*> SelectScenes(const std::vector<std::string>& names) const;
  /// Path of the map expansion file of a location: <dataroot>/maps/expansion/<location>.json.
  std::string MapExpansionPath(const std::string& location) const;
  /// Total number of camera frames over all scenes.
  size_t CameraFrameCount() const;

 private:
  std::string dataroot_;
  std::string version_;
  std::vector<SceneInfo> scenes_;
};

/// The table directory of a dataroot when the caller did not name one: the
/// only directory under `dataroot` that holds scene.json (e.g. "v1.0-mini").
/// Throws DriveError naming the dataroot when there is none or several.
std::string FindTableVersion(const std::string& dataroot);

}  // namespace mapunc::drive
