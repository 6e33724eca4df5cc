// Timing of the recorded-drive path: table loading, 10 Hz resampling,
// ground-truth map extraction and image reads (what mapunc-bridge does per
// event at --rate 0), on an existing dataroot.
//   bench_drive --dataroot DIR [--version V] [--json OUT]
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "bridge/image_loader.hpp"
#include "common/args.hpp"
#include "common/time.hpp"
#include "drive/ground_truth_map.hpp"
#include "drive/nuscenes_drive.hpp"
#include "drive/track_resampler.hpp"

using namespace mapunc;

namespace {
double Percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<size_t>(q * (v.size() - 1) + 0.5))];
}
double Mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return v.empty() ? 0.0 : s / v.size();
}
}  // namespace

int main(int argc, char** argv) {
  try {
    const Args args(argc, argv, {"dataroot", "version", "json"}, {});
    if (args.Help()) {
      std::printf(
          "usage: bench_drive --dataroot DIR [--version V] [--json OUT]\n"
          "Times NuScenesDrive::Load, the 10 Hz resampler, ground-truth extraction per tick and\n"
          "image file reads over every camera frame of the drive (run it twice for a warm "
          "cache).\n");
      return 0;
    }
    const std::string root = args.Required("dataroot");
    std::string version = args.Get("version");
    if (version.empty())
      for (const auto& e : std::filesystem::directory_iterator(root))
        if (e.is_directory() && e.path().filename().string().rfind("v1.0-", 0) == 0)
          version = e.path().filename().string();

    int64_t t = MonoNowNs();
    const drive::NuScenesDrive d = drive::NuScenesDrive::Load(root, version);
    const double load_s = 1e-9 * (MonoNowNs() - t);

    std::vector<double> resample_us, gt_ms;
    std::map<std::string, std::unique_ptr<drive::MapExpansion>> maps;
    double map_load_s = 0;
    size_t ticks = 0, elements = 0;
    for (const drive::SceneInfo& s : d.scenes()) {
      if (!maps.count(s.location)) {
        t = MonoNowNs();
        maps[s.location] = std::make_unique<drive::MapExpansion>(
            drive::MapExpansion::Load(d.MapExpansionPath(s.location)));
        map_load_s += 1e-9 * (MonoNowNs() - t);
      }
      const drive::TrackResampler r(s);
      for (int64_t tick : r.TickStamps()) {
        t = MonoNowNs();
        const EgoState ego = r.EgoAt(tick);
        const TrackedObjects objs = r.TracksAt(tick);
        resample_us.push_back(1e-3 * (MonoNowNs() - t));
        t = MonoNowNs();
        elements += drive::ExtractGroundTruth(*maps[s.location], ego.pose.Planar()).size();
        gt_ms.push_back(1e-6 * (MonoNowNs() - t));
        ++ticks;
        (void)objs;
      }
    }

    std::vector<uint8_t> buf;
    size_t images = 0, bytes = 0, failed = 0;
    t = MonoNowNs();
    for (const drive::SceneInfo& s : d.scenes())
      for (const drive::CameraFrame& f : s.camera_frames) {
        const bridge::ImageResult res =
            bridge::ReadImageFile(f.image_path, f.fileformat, 4320000, buf);
        if (!res.ok()) {
          ++failed;
          continue;
        }
        ++images;
        bytes += buf.size();
      }
    const double read_s = 1e-9 * (MonoNowNs() - t);

    std::printf("drive %s/%s: %zu scenes, %zu camera frames, %zu ticks\n", root.c_str(),
                version.c_str(), d.scenes().size(), d.CameraFrameCount(), ticks);
    std::printf("  load tables            %.3f s\n", load_s);
    std::printf("  load map expansion(s)  %.3f s\n", map_load_s);
    std::printf("  resample (ego+tracks)  mean %.1f us, p95 %.1f us per tick\n", Mean(resample_us),
                Percentile(resample_us, 0.95));
    std::printf(
        "  ground-truth map       mean %.3f ms, p95 %.3f ms, max %.3f ms per tick (%.1f "
        "elements)\n",
        Mean(gt_ms), Percentile(gt_ms, 0.95), Percentile(gt_ms, 1.0),
        ticks ? static_cast<double>(elements) / ticks : 0.0);
    std::printf(
        "  image reads            %zu files, %.1f MB in %.3f s: %.0f images/s, %.0f MB/s (%zu "
        "failed)\n",
        images, bytes / 1e6, read_s, images / std::max(read_s, 1e-9),
        bytes / 1e6 / std::max(read_s, 1e-9), failed);
    if (args.Has("json")) {
      nlohmann::json j = {{"load_tables_s", load_s},
                          {"load_maps_s", map_load_s},
                          {"resample_us_mean", Mean(resample_us)},
                          {"gt_ms_mean", Mean(gt_ms)},
                          {"gt_ms_p95", Percentile(gt_ms, 0.95)},
                          {"images_per_s", images / std::max(read_s, 1e-9)},
                          {"image_mb_per_s", bytes / 1e6 / std::max(read_s, 1e-9)}};
      std::ofstream(args.Get("json")) << j.dump(2) << "\n";
    }
    return failed == 0 ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_drive: %s\n", e.what());
    return 2;
  }
}
