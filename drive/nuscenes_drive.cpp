#include "drive/nuscenes_drive.hpp"

#include <algorithm>
#include <cctype>
#include <filesystem>

#include "drive/nuscenes_join.hpp"
#include "drive/nuscenes_tables.hpp"

namespace mapunc::drive {

namespace fs = std::filesystem;

namespace {

std::string Lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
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

  const NuScenesTables tables = LoadNuScenesTables(dir);
  SamplePositions positions;
  drive.scenes_ = JoinScenesAndSampleChains(tables, &positions);
  CheckEverySampleIsOnItsSceneChain(tables, positions);
  AttachAnnotations(tables, positions, &drive.scenes_);
  AttachCameraFramesAndEgoPoses(tables, positions, root, &drive.scenes_);
  OrderAndIndexCameraFrames(&drive.scenes_);
  return drive;
}

const SceneInfo* NuScenesDrive::FindScene(const std::string& name) const {
  for (const SceneInfo& s : scenes_)
    if (s.name == name) return &s;
  return nullptr;
}

std::vector<const SceneInfo*> NuScenesDrive::SelectScenes(
    const std::vector<std::string>& names) const {
  std::vector<const SceneInfo*> out;
  if (names.empty()) {
    for (const SceneInfo& s : scenes_) out.push_back(&s);
    return out;
  }
  for (const std::string& n : names) {
    const SceneInfo* s = FindScene(n);
    if (!s) {
      std::string known;
      for (const SceneInfo& sc : scenes_) known += (known.empty() ? "" : ", ") + sc.name;
      throw DriveError("scene '" + n + "' is not in " + dataroot_ + "/" + version_ +
                       " (scenes: " + known + ")");
    }
    if (std::find(out.begin(), out.end(), s) == out.end()) out.push_back(s);
  }
  return out;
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
