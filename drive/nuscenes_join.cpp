#include "drive/nuscenes_join.hpp"

#include <algorithm>
#include <unordered_set>

#include "common/log.hpp"

namespace mapunc::drive {

using namespace json_fields;

namespace {

int CameraIndexOf(const std::string& channel) {
  for (int i = 0; i < kNumCameras; ++i)
    if (channel == kCameraChannels[i]) return i;
  return -1;
}

CameraCalibration CalibrationOf(const Json& cs, const std::string& cs_file,
                                const std::string& channel, int width, int height) {
  const Where wc{cs_file, cs};
  CameraCalibration c;
  c.channel = channel;
  c.width = width;
  c.height = height;
  c.sensor_to_ego.translation = Vec3(wc, "translation");
  c.sensor_to_ego.rotation = Quat(wc, "rotation");
  const Json& k = Field(wc, "camera_intrinsic");
  if (!k.is_array() || k.size() != 3) Fail(wc, "camera_intrinsic", "is not a 3x3 matrix");
  double m[3][3];
  for (int r = 0; r < 3; ++r) {
    if (!k[r].is_array() || k[r].size() != 3) Fail(wc, "camera_intrinsic", "is not a 3x3 matrix");
    for (int col = 0; col < 3; ++col) {
      if (!k[r][col].is_number()) Fail(wc, "camera_intrinsic", "has a non-numeric entry");
      m[r][col] = k[r][col].get<double>();
    }
  }
  if (!(m[0][0] > 0 && m[1][1] > 0))
    Fail(wc, "camera_intrinsic", "has a non-positive focal length");
  c.fx = m[0][0];
  c.fy = m[1][1];
  c.cx = m[0][2];
  c.cy = m[1][2];
  return c;
}

// The scene of one scene row with its sample chain; positions of its samples
// are recorded as scene `scene_index`.
SceneInfo SceneWithSampleChain(const NuScenesTables& t, const Json& sr, size_t scene_index,
                               SamplePositions* positions) {
  const Where w{t.scene.file, sr};
  SceneInfo s;
  s.token = String(w, "token");
  s.name = String(w, "name");
  s.description = String(w, "description");
  s.log_token = String(w, "log_token");
  const Json& lr = t.log.Get(w, "log_token", s.log_token);
  s.location = String(Where{t.log.file, lr}, "location");
  s.condition = ConditionOfDescription(s.description);
  const std::string first = String(w, "first_sample_token");
  const std::string last = String(w, "last_sample_token");
  t.sample.Get(w, "last_sample_token", last);
  std::string tok = first;
  std::unordered_set<std::string> seen;
  while (!tok.empty()) {
    const Json& smp = t.sample.Get(w, "first_sample_token/next", tok);
    const Where ws{t.sample.file, smp};
    if (!seen.insert(tok).second) Fail(ws, "next", "forms a cycle");
    if (String(ws, "scene_token") != s.token)
      Fail(ws, "scene_token", "differs from the scene " + s.token + " whose chain reaches it");
    Sample sample;
    sample.token = tok;
    sample.timestamp_us = Int(ws, "timestamp");
    if (!s.samples.empty() && sample.timestamp_us <= s.samples.back().timestamp_us)
      Fail(ws, "timestamp", "does not increase along the sample chain");
    (*positions)[tok] = {scene_index, s.samples.size()};
    s.samples.push_back(std::move(sample));
    const std::string nx = OptionalString(ws, "next");
    if (tok == last && !nx.empty()) {
      // The chain may go on in real data only within the scene; stop at last_sample_token.
      break;
    }
    tok = nx;
  }
  if (s.samples.empty() || s.samples.back().token != last)
    Fail(w, "last_sample_token", "is not the end of the sample chain from first_sample_token");
  return s;
}

}  // namespace

std::vector<SceneInfo> JoinScenesAndSampleChains(const NuScenesTables& t,
                                                 SamplePositions* positions) {
  std::vector<SceneInfo> scenes;
  for (const Json& sr : t.scene.rows)
    scenes.push_back(SceneWithSampleChain(t, sr, scenes.size(), positions));
  return scenes;
}

void CheckEverySampleIsOnItsSceneChain(const NuScenesTables& t, const SamplePositions& positions) {
  for (const Json& smp : t.sample.rows) {
    const Where ws{t.sample.file, smp};
    const std::string scene_tok = String(ws, "scene_token");
    t.scene.Get(ws, "scene_token", scene_tok);
    if (!positions.count(String(ws, "token")))
      Fail(ws, "token", "is not on the sample chain of its scene " + scene_tok);
  }
}

void AttachAnnotations(const NuScenesTables& t, const SamplePositions& positions,
                       std::vector<SceneInfo>* scenes) {
  std::unordered_map<std::string, uint32_t> instance_id;
  for (size_t i = 0; i < t.instance.rows.size(); ++i)
    instance_id[t.instance.rows[i]["token"].get<std::string>()] = static_cast<uint32_t>(i + 1);
  for (const Json& ar : t.sample_annotation.rows) {
    const Where w{t.sample_annotation.file, ar};
    Annotation a;
    a.token = String(w, "token");
    a.sample_token = String(w, "sample_token");
    t.sample.Get(w, "sample_token", a.sample_token);
    a.instance_token = String(w, "instance_token");
    const Json& ir = t.instance.Get(w, "instance_token", a.instance_token);
    const Where wi{t.instance.file, ir};
    const std::string cat_tok = String(wi, "category_token");
    a.category =
        String(Where{t.category.file, t.category.Get(wi, "category_token", cat_tok)}, "name");
    a.cls = AgentClassOfCategory(a.category);
    a.instance_id = instance_id.at(a.instance_token);
    a.translation = Vec3(w, "translation");
    a.size_wlh = Vec3(w, "size");
    a.rotation = Quat(w, "rotation");
    const std::string vis_tok = OptionalString(w, "visibility_token");
    if (!vis_tok.empty())
      a.visibility = String(
          Where{t.visibility.file, t.visibility.Get(w, "visibility_token", vis_tok)}, "level");
    for (const std::string& at : StringList(w, "attribute_tokens"))
      t.attribute.Get(w, "attribute_tokens", at);
    const SamplePosition& pos = positions.at(a.sample_token);
    Sample& smp = (*scenes)[pos.scene].samples[pos.sample];
    a.timestamp_us = smp.timestamp_us;
    smp.annotations.push_back(std::move(a));
  }
}

void AttachCameraFramesAndEgoPoses(const NuScenesTables& t, const SamplePositions& positions,
                                   const std::filesystem::path& root,
                                   std::vector<SceneInfo>* scenes) {
  std::unordered_set<std::string> unknown_cameras;
  std::vector<std::unordered_set<int64_t>> pose_times(scenes->size());
  for (const Json& r : t.sample_data.rows) {
    const Where w{t.sample_data.file, r};
    const std::string sample_tok = String(w, "sample_token");
    t.sample.Get(w, "sample_token", sample_tok);
    const size_t si = positions.at(sample_tok).scene;
    SceneInfo& scene = (*scenes)[si];
    const std::string ep_tok = String(w, "ego_pose_token");
    const Where we{t.ego_pose.file, t.ego_pose.Get(w, "ego_pose_token", ep_tok)};
    Pose3 ego;
    ego.translation = Vec3(we, "translation");
    ego.rotation = Quat(we, "rotation");
    const int64_t ep_time = Int(we, "timestamp");
    if (pose_times[si].insert(ep_time).second) scene.ego_poses.push_back({ep_time, ego});

    const std::string cs_tok = String(w, "calibrated_sensor_token");
    const Json& cs = t.calibrated_sensor.Get(w, "calibrated_sensor_token", cs_tok);
    const Where wcs{t.calibrated_sensor.file, cs};
    const std::string sensor_tok = String(wcs, "sensor_token");
    const Where wsen{t.sensor.file, t.sensor.Get(wcs, "sensor_token", sensor_tok)};
    if (String(wsen, "modality") != "camera") continue;
    const std::string channel = String(wsen, "channel");
    const int cam = CameraIndexOf(channel);
    if (cam < 0) {
      if (unknown_cameras.insert(channel).second)
        LOG_WARN("drive", t.sample_data.file
                              << ": camera channel " << channel
                              << " is not one of the six rig cameras; its frames are ignored");
      continue;
    }
    CameraFrame f;
    f.token = String(w, "token");
    f.sample_token = sample_tok;
    f.channel = channel;
    f.camera_index = cam;
    f.filename = String(w, "filename");
    f.image_path = (root / f.filename).lexically_normal().string();
    f.fileformat = String(w, "fileformat");
    f.timestamp_us = Int(w, "timestamp");
    f.is_key_frame = Bool(w, "is_key_frame");
    f.width = static_cast<int>(Int(w, "width"));
    f.height = static_cast<int>(Int(w, "height"));
    if (f.width <= 0 || f.height <= 0) Fail(w, "width", "camera image size must be positive");
    f.calibration = CalibrationOf(cs, t.calibrated_sensor.file, channel, f.width, f.height);
    f.ego_pose = ego;
    scene.camera_frames.push_back(std::move(f));
  }
}

void OrderAndIndexCameraFrames(std::vector<SceneInfo>* scenes) {
  for (SceneInfo& s : *scenes) {
    std::stable_sort(s.camera_frames.begin(), s.camera_frames.end(),
                     [](const CameraFrame& a, const CameraFrame& b) {
                       if (a.timestamp_us != b.timestamp_us) return a.timestamp_us < b.timestamp_us;
                       return a.camera_index < b.camera_index;
                     });
    std::sort(s.ego_poses.begin(), s.ego_poses.end(),
              [](const EgoPoseRecord& a, const EgoPoseRecord& b) {
                return a.timestamp_us < b.timestamp_us;
              });
    for (size_t i = 0; i < s.camera_frames.size(); ++i) {
      const CameraFrame& f = s.camera_frames[i];
      if (!s.has_camera[f.camera_index]) {
        s.has_camera[f.camera_index] = true;
        s.rig[f.camera_index] = f.calibration;
      }
      s.camera_frame_indices[f.camera_index].push_back(static_cast<int>(i));
    }
  }
}

}  // namespace mapunc::drive
