#include "run/run_drive.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <vector>

#include "common/args.hpp"
#include "common/camera_model.hpp"
#include "dds/topic_registry.hpp"
#include "drive/nuscenes_drive.hpp"
#include "run/child_process.hpp"

namespace mapunc::run {

namespace fs = std::filesystem;

std::string FindDriveVersion(const std::string& dataroot) {
  std::vector<std::string> found;
  if (fs::is_directory(dataroot))
    for (const auto& e : fs::directory_iterator(dataroot))
      if (e.is_directory() && fs::exists(e.path() / "scene.json"))
        found.push_back(e.path().filename().string());
  std::sort(found.begin(), found.end());
  return found.size() == 1 ? found[0] : (found.empty() ? "" : "?");
}

namespace {

// A --scene the drive does not have stops the run before any service starts (the bridge
// would refuse it, and the run go on without a drive).
void CheckScenes(const RunOptions& o) {
  if (!o.scenes.empty())
    (void)drive::NuScenesDrive::Load(o.drive, o.version).SelectScenes(o.scenes);
}

}  // namespace

void EnsureDrive(RunOptions* o) {
  std::string v = o->version.empty() ? FindDriveVersion(o->drive) : o->version;
  if (v == "?") throw ArgError("drive " + o->drive + " holds several versions: pass --version");
  if (!v.empty() && fs::exists(fs::path(o->drive) / v / "scene.json")) {
    o->version = v;
    CheckScenes(*o);
    return;
  }
  std::fprintf(stderr, "mapunc run: no drive in %s: generating the default one\n",
               o->drive.c_str());
  fs::create_directories(
      fs::path(o->drive).parent_path().empty() ? fs::path(".") : fs::path(o->drive).parent_path());
  ChildProcess synth("synth", {o->self, "synth", "--out", o->drive, "--preset", "default"}, "");
  const auto s = synth.WaitFor(std::chrono::hours(2));
  if (!s || !s->Success())
    throw std::runtime_error("mapunc synth --out " + o->drive + " failed (" +
                             (s ? s->Describe() : "timeout") + ")");
  std::ofstream(fs::path(o->drive) / ".complete").put('\n');
  o->version = FindDriveVersion(o->drive);
  if (o->version.empty() || o->version == "?")
    throw std::runtime_error("the generated drive in " + o->drive + " has no single version");
  CheckScenes(*o);
}

std::map<std::string, double> RecordedCameraRates(const RunOptions& o) {
  std::map<std::string, double> rates;
  try {
    const auto drive = drive::NuScenesDrive::Load(o.drive, o.version);
    const std::vector<const drive::SceneInfo*> scenes = drive.SelectScenes(o.scenes);
    for (int c = 0; c < kNumCameras; ++c) {
      double frames = 0, span_s = 0;
      for (const drive::SceneInfo* s : scenes) {
        const auto& idx = s->FramesOfCamera(c);
        if (idx.size() < 2) continue;
        frames += static_cast<double>(idx.size() - 1);
        span_s += 1e-9 * (s->camera_frames[idx.back()].stamp_ns() -
                          s->camera_frames[idx.front()].stamp_ns());
      }
      if (span_s > 0) rates[dds::CameraImageTopic(kCameraChannels[c])] = frames / span_s;
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mapunc run: cannot read camera rates of the drive: %s\n", e.what());
  }
  return rates;
}

}  // namespace mapunc::run
