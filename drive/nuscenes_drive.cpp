#include "drive/nuscenes_drive.hpp"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <unordered_set>

#include "common/log.hpp"
#include "drive/json_fields.hpp"

namespace mapunc::drive {

namespace fs = std::filesystem;
using namespace json_fields;

namespace {

const char* const kTables[] = {
    "attribute", "calibrated_sensor", "category",    "ego_pose", "instance", "log",       "map",
    "sample",    "sample_annotation", "sample_data", "scene",    "sensor",   "visibility"};

int CameraIndexOf(const std::string& channel) {
  for (int i = 0; i < kNumCameras; ++i)
    if (channel == kCameraChannels[i]) return i;
  return -1;
}

std::string Lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// Table rows keyed by token, with the file name kept for messages.
struct Table {
  std::string file;
  Json rows;
  std::unordered_map<std::string, size_t> index;

  const Json& Get(const Where& from, const std::string& field, const std::string& token) const {
    auto it = index.find(token);
    if (it == index.end())
      Fail(from, field,
           "refers to token '" + token + "' which is not in " + file + " (dangling token)");
    return rows[it->second];
  }
  bool Has(const std::string& token) const { return index.count(token) > 0; }
};

Table LoadTable(const fs::path& dir, const std::string& name) {
  Table t;
  const fs::path p = dir / (name + ".json");
  t.file = p.string();
  if (!fs::exists(p)) throw DriveError(t.file + ": missing table " + name + ".json");
  t.rows = ReadJsonFile(t.file);
  if (!t.rows.is_array()) throw DriveError(t.file + ": malformed table: top level is not a list");
  t.index.reserve(t.rows.size());
  for (size_t i = 0; i < t.rows.size(); ++i) {
    const Where w{t.file, t.rows[i]};
    const std::string tok = String(w, "token");
    if (!t.index.emplace(tok, i).second) throw DriveError(t.file + ": duplicate token " + tok);
  }
  return t;
}

CameraCalibration CalibrationOf(const Where& w, const Json& cs, const std::string& cs_file,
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
  (void)w;
  return c;
}

}  // namespace

AgentClass AgentClassOfCategory(const std::string& name) {
  auto starts = [&](const char* p) { return name.rfind(p, 0) == 0; };
  if (starts("vehicle.bicycle") || starts("vehicle.motorcycle")) return AgentClass::kCyclist;
  if (starts("vehicle.")) return AgentClass::kVehicle;
  if (starts("human.pedestrian")) return AgentClass::kPedestrian;
  return AgentClass::kOther;
}

std::string ConditionOfDescription(const std::string& description) {
  const std::string d = Lower(description);
  bool night = false, rain = false;
  std::string word;
  auto flush = [&] {
    if (word == "night") night = true;
    if (word == "rain" || word == "rainy" || word == "raining") rain = true;
    word.clear();
  };
  for (char c : d) {
    if (std::isalpha(static_cast<unsigned char>(c)))
      word += c;
    else
      flush();
  }
  flush();
  if (night) return "night";
  if (rain) return "rain";
  return "day";
}

int CameraSet::Count() const {
  int n = 0;
  for (int i : frame_index) n += i >= 0;
  return n;
}

int64_t SceneInfo::start_ns() const {
  int64_t t = INT64_MAX;
  if (!samples.empty()) t = std::min(t, samples.front().stamp_ns());
  if (!camera_frames.empty()) t = std::min(t, camera_frames.front().stamp_ns());
  return t == INT64_MAX ? 0 : t;
}

int64_t SceneInfo::end_ns() const {
  int64_t t = INT64_MIN;
  if (!samples.empty()) t = std::max(t, samples.back().stamp_ns());
  if (!camera_frames.empty()) t = std::max(t, camera_frames.back().stamp_ns());
  return t == INT64_MIN ? 0 : t;
}

Pose3 SceneInfo::EgoPoseAt(int64_t t_ns) const {
  if (ego_poses.empty()) return Pose3();
  const double t_us = static_cast<double>(t_ns) * 1e-3;
  auto it = std::lower_bound(ego_poses.begin(), ego_poses.end(), t_us,
                             [](const EgoPoseRecord& r, double t) { return r.timestamp_us < t; });
  if (it == ego_poses.begin()) return ego_poses.front().pose;
  if (it == ego_poses.end()) return ego_poses.back().pose;
  const EgoPoseRecord& b = *it;
  const EgoPoseRecord& a = *(it - 1);
  const double span = static_cast<double>(b.timestamp_us - a.timestamp_us);
  const double f = span > 0 ? (t_us - a.timestamp_us) / span : 0.0;
  Pose3 p;
  p.translation = a.pose.translation + f * (b.pose.translation - a.pose.translation);
  p.rotation = a.pose.rotation.slerp(f, b.pose.rotation);
  return p;
}

CameraSet SceneInfo::NearestCameraSet(int64_t t_ns, int64_t max_offset_ns) const {
  CameraSet set;
  set.stamp_ns = t_ns;
  for (int c = 0; c < kNumCameras; ++c) {
    const std::vector<int>& idx = camera_frame_indices[c];
    if (idx.empty()) continue;
    auto it = std::lower_bound(idx.begin(), idx.end(), t_ns,
                               [&](int i, int64_t t) { return camera_frames[i].stamp_ns() < t; });
    int best = -1;
    int64_t best_dt = INT64_MAX;
    for (auto cand : {it, it == idx.begin() ? idx.end() : it - 1}) {
      if (cand == idx.end()) continue;
      const int64_t dt = std::llabs(camera_frames[*cand].stamp_ns() - t_ns);
      if (dt < best_dt) best_dt = dt, best = *cand;
    }
    if (best >= 0 && best_dt <= max_offset_ns) set.frame_index[c] = best;
  }
  return set;
}

NuScenesDrive NuScenesDrive::Load(const std::string& dataroot, const std::string& version) {
  NuScenesDrive drive;
  std::error_code ec;
  const fs::path root = fs::absolute(dataroot, ec);
  drive.dataroot_ = root.lexically_normal().string();
  while (drive.dataroot_.size() > 1 && drive.dataroot_.back() == '/') drive.dataroot_.pop_back();
  drive.version_ = version;
  const fs::path dir = root / version;
  if (!fs::is_directory(dir))
    throw DriveError(dir.string() + ": no such table directory (check --dataroot and --version)");

  std::unordered_map<std::string, Table> t;
  for (const char* name : kTables) t.emplace(name, LoadTable(dir, name));
  const Table& scene_t = t.at("scene");
  const Table& sample_t = t.at("sample");
  const Table& sd_t = t.at("sample_data");
  const Table& ep_t = t.at("ego_pose");
  const Table& cs_t = t.at("calibrated_sensor");
  const Table& sensor_t = t.at("sensor");
  const Table& log_t = t.at("log");
  const Table& ann_t = t.at("sample_annotation");
  const Table& inst_t = t.at("instance");
  const Table& cat_t = t.at("category");
  const Table& vis_t = t.at("visibility");

  // Scenes in table order; samples by following the chain.
  std::unordered_map<std::string, size_t> scene_of_sample;  // sample token -> scene index
  std::unordered_map<std::string, std::pair<size_t, size_t>> sample_pos;  // -> (scene, sample)
  for (const Json& sr : scene_t.rows) {
    const Where w{scene_t.file, sr};
    SceneInfo s;
    s.token = String(w, "token");
    s.name = String(w, "name");
    s.description = String(w, "description");
    s.log_token = String(w, "log_token");
    const Json& lr = log_t.Get(w, "log_token", s.log_token);
    s.location = String(Where{log_t.file, lr}, "location");
    s.condition = ConditionOfDescription(s.description);
    const std::string first = String(w, "first_sample_token");
    const std::string last = String(w, "last_sample_token");
    sample_t.Get(w, "last_sample_token", last);
    std::string tok = first;
    std::unordered_set<std::string> seen;
    while (!tok.empty()) {
      const Json& smp = sample_t.Get(w, "first_sample_token/next", tok);
      const Where ws{sample_t.file, smp};
      if (!seen.insert(tok).second) Fail(ws, "next", "forms a cycle");
      if (String(ws, "scene_token") != s.token)
        Fail(ws, "scene_token", "differs from the scene " + s.token + " whose chain reaches it");
      Sample sample;
      sample.token = tok;
      sample.timestamp_us = Int(ws, "timestamp");
      if (!s.samples.empty() && sample.timestamp_us <= s.samples.back().timestamp_us)
        Fail(ws, "timestamp", "does not increase along the sample chain");
      scene_of_sample[tok] = drive.scenes_.size();
      sample_pos[tok] = {drive.scenes_.size(), s.samples.size()};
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
    drive.scenes_.push_back(std::move(s));
  }
  // Samples that no scene chain reaches are an inconsistent table.
  for (const Json& smp : sample_t.rows) {
    const Where ws{sample_t.file, smp};
    const std::string scene_tok = String(ws, "scene_token");
    scene_t.Get(ws, "scene_token", scene_tok);
    if (!scene_of_sample.count(String(ws, "token")))
      Fail(ws, "token", "is not on the sample chain of its scene " + scene_tok);
  }

  // Annotations, attached to their samples.
  std::unordered_map<std::string, uint32_t> instance_id;
  for (size_t i = 0; i < inst_t.rows.size(); ++i)
    instance_id[inst_t.rows[i]["token"].get<std::string>()] = static_cast<uint32_t>(i + 1);
  for (const Json& ar : ann_t.rows) {
    const Where w{ann_t.file, ar};
    Annotation a;
    a.token = String(w, "token");
    a.sample_token = String(w, "sample_token");
    sample_t.Get(w, "sample_token", a.sample_token);
    a.instance_token = String(w, "instance_token");
    const Json& ir = inst_t.Get(w, "instance_token", a.instance_token);
    const Where wi{inst_t.file, ir};
    const std::string cat_tok = String(wi, "category_token");
    a.category = String(Where{cat_t.file, cat_t.Get(wi, "category_token", cat_tok)}, "name");
    a.cls = AgentClassOfCategory(a.category);
    a.instance_id = instance_id.at(a.instance_token);
    a.translation = Vec3(w, "translation");
    a.size_wlh = Vec3(w, "size");
    a.rotation = Quat(w, "rotation");
    const std::string vis_tok = OptionalString(w, "visibility_token");
    if (!vis_tok.empty())
      a.visibility = String(Where{vis_t.file, vis_t.Get(w, "visibility_token", vis_tok)}, "level");
    for (const std::string& at : StringList(w, "attribute_tokens"))
      t.at("attribute").Get(w, "attribute_tokens", at);
    const auto [si, k] = sample_pos.at(a.sample_token);
    Sample& smp = drive.scenes_[si].samples[k];
    a.timestamp_us = smp.timestamp_us;
    smp.annotations.push_back(std::move(a));
  }

  // sample_data: camera frames and the dense ego poses.
  std::unordered_set<std::string> unknown_cameras;
  std::vector<std::unordered_set<int64_t>> pose_times(drive.scenes_.size());
  for (const Json& r : sd_t.rows) {
    const Where w{sd_t.file, r};
    const std::string sample_tok = String(w, "sample_token");
    sample_t.Get(w, "sample_token", sample_tok);
    const size_t si = scene_of_sample.at(sample_tok);
    SceneInfo& scene = drive.scenes_[si];
    const std::string ep_tok = String(w, "ego_pose_token");
    const Where we{ep_t.file, ep_t.Get(w, "ego_pose_token", ep_tok)};
    Pose3 ego;
    ego.translation = Vec3(we, "translation");
    ego.rotation = Quat(we, "rotation");
    const int64_t ep_time = Int(we, "timestamp");
    if (pose_times[si].insert(ep_time).second) scene.ego_poses.push_back({ep_time, ego});

    const std::string cs_tok = String(w, "calibrated_sensor_token");
    const Json& cs = cs_t.Get(w, "calibrated_sensor_token", cs_tok);
    const Where wcs{cs_t.file, cs};
    const std::string sensor_tok = String(wcs, "sensor_token");
    const Where wsen{sensor_t.file, sensor_t.Get(wcs, "sensor_token", sensor_tok)};
    if (String(wsen, "modality") != "camera") continue;
    const std::string channel = String(wsen, "channel");
    const int cam = CameraIndexOf(channel);
    if (cam < 0) {
      if (unknown_cameras.insert(channel).second)
        LOG_WARN("drive", sd_t.file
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
    f.calibration = CalibrationOf(w, cs, cs_t.file, channel, f.width, f.height);
    f.ego_pose = ego;
    scene.camera_frames.push_back(std::move(f));
  }

  for (SceneInfo& s : drive.scenes_) {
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
  return drive;
}

const SceneInfo* NuScenesDrive::FindScene(const std::string& name) const {
  for (const SceneInfo& s : scenes_)
    if (s.name == name) return &s;
  return nullptr;
}

std::string NuScenesDrive::MapExpansionPath(const std::string& location) const {
  return (fs::path(dataroot_) / "maps" / "expansion" / (location + ".json")).string();
}

size_t NuScenesDrive::CameraFrameCount() const {
  size_t n = 0;
  for (const SceneInfo& s : scenes_) n += s.camera_frames.size();
  return n;
}

std::string FindTableVersion(const std::string& dataroot) {
  namespace fs = std::filesystem;
  std::vector<std::string> found;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(dataroot, ec))
    if (entry.is_directory() && fs::exists(entry.path() / "scene.json"))
      found.push_back(entry.path().filename().string());
  if (ec) throw DriveError(dataroot + ": cannot list the dataroot: " + ec.message());
  if (found.size() != 1)
    throw DriveError(dataroot + ": cannot tell the table version (" + std::to_string(found.size()) +
                     " directories hold scene.json); pass --version");
  std::sort(found.begin(), found.end());
  return found.front();
}

}  // namespace mapunc::drive
