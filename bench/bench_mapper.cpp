// Mapper speed: one six-camera 1600x900 JPEG set mapped repeatedly on one
// core, against just decoding the same six JPEGs at full resolution
// (cv::imdecode, IMREAD_COLOR), interleaved in the same run so both see the
// same machine load. The mapper decodes at the reduced scale it works at
// (IMREAD_REDUCED_GRAYSCALE_<N>, configs/mapper.yaml bev.decode_reduction),
// which is part of its design and included in map_ms.
//
// Input: a keyframe of a recorded drive with that drive's own calibration and
// ego poses (--drive DIR [--sample TOKEN]: the named sample, else the first
// one with all six cameras; its annotated boxes are given as tracked objects),
// six JPEGs with the synthetic rig (--images DIR),
// else a synthetic road rendered through the nuScenes rig and JPEG-encoded (q 90).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <vector>

#include "common/args.hpp"
#include "common/config_reader.hpp"
#include "common/file_io.hpp"
#include "drive/nuscenes_drive.hpp"
#include "mapping/ground_renderer.hpp"
#include "mapping/mapper_interface.hpp"
#include "tools/drive_camera_set.hpp"

namespace {

using mapunc::mapping::CameraFrame;
using mapunc::mapping::CameraSet;

double Percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const double k = p * (v.size() - 1);
  const size_t i = static_cast<size_t>(k);
  const double f = k - i;
  return i + 1 < v.size() ? v[i] * (1 - f) + v[i + 1] * f : v[i];
}

CameraSet SyntheticSet() {
  const auto scene = mapunc::mapping::StraightRoad(7.0, {-3.5, 0.0, 3.5}, true, 14.0);
  CameraSet set;
  set.stamp_ns = 1'000'000'000;
  int k = 0;
  for (const auto& cal : mapunc::mapping::NuScenesRig()) {
    CameraFrame f;
    f.calibration = cal;
    f.stamp_ns = set.stamp_ns;
    const cv::Mat img = mapunc::mapping::RenderCamera(cal, scene, {0, 0, 0}, 4.0, 100 + k++);
    cv::imencode(".jpg", img, f.jpeg, {cv::IMWRITE_JPEG_QUALITY, 90});
    set.cameras.push_back(std::move(f));
  }
  return set;
}

// The keyframe `sample` (empty: the first with all six cameras) of a
// recorded drive, as `mapunc map` gives it to the mapper (tools/drive_camera_set.hpp:
// each camera's nearest frame with its own calibration and the ego pose at its
// exposure, the body's tilt over `tilt_window_s`). Empty set and `error` when
// there is none.
CameraSet DriveSet(const std::string& dataroot, const std::string& version,
                   const std::string& sample, double tilt_window_s, std::string* input,
                   std::string* error) {
  const auto drv = mapunc::drive::NuScenesDrive::Load(
      dataroot, version.empty() ? mapunc::drive::FindTableVersion(dataroot) : version);
  for (const auto& scene : drv.scenes()) {
    for (const auto& s : scene.samples) {
      if (!sample.empty() && s.token != sample) continue;
      if (sample.empty() && scene.NearestCameraSet(s.stamp_ns()).Count() < mapunc::kNumCameras)
        continue;
      std::string unreadable;
      CameraSet set =
          mapunc::tools::CameraSetAt(scene, s.stamp_ns(), tilt_window_s,
                                     [&unreadable](const std::string& path) { unreadable = path; });
      if (!unreadable.empty()) {
        *error = "cannot read " + unreadable;
        return {};
      }
      // The keyframe's annotated boxes stand in for the tracks topic (object mask).
      for (const auto& a : s.annotations) {
        mapunc::AgentState o;
        o.id = a.instance_id;
        o.cls = a.cls;
        o.x_m = a.translation.x();
        o.y_m = a.translation.y();
        o.z_m = a.translation.z();
        o.yaw_rad = a.yaw();
        o.length_m = a.length_m();
        o.width_m = a.width_m();
        o.height_m = a.height_m();
        set.tracked_objects.push_back(o);
      }
      *input = "drive " + dataroot + ", " + scene.name + ", sample " + s.token + " (" +
               std::to_string(set.cameras.size()) + " cameras, the drive's calibration, " +
               std::to_string(set.tracked_objects.size()) + " annotated boxes" +
               (set.body_tilt ? ", the body's tilt from the ego poses" : "") + ")";
      return set;
    }
  }
  *error = sample.empty() ? "no keyframe with six cameras in " + dataroot
                          : "no sample " + sample + " in " + dataroot;
  return {};
}

double Ms(std::chrono::steady_clock::time_point a, std::chrono::steady_clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}

}  // namespace

static int Run(int argc, char** argv) {
  mapunc::Args args(argc, argv,
                    {"json", "config", "iterations", "images", "drive", "sample", "version"}, {});
  if (args.Help()) {
    std::printf(
        "usage: bench_mapper [--json OUT] [--config configs/mapper.yaml] [--iterations N]\n"
        "                    [--images DIR | --drive DIR [--sample TOKEN] [--version V]]\n"
        "  --images DIR  six JPEGs named <CHANNEL>.jpg plus rig from the synthetic default\n"
        "                calibration (a drive's first camera set copied there); default:\n"
        "                a synthetic rendered road\n"
        "  --drive DIR   a recorded nuScenes dataroot: the keyframe --sample TOKEN (default:\n"
        "                the first with all six cameras), with the drive's own calibration\n");
    return 0;
  }
  cv::setNumThreads(1);  // one core, as the target says
  const int iterations = args.Int("iterations", 60);
  auto cfg = mapunc::ConfigReader::FromFile(args.Get("config", "configs/mapper.yaml"));
  auto section = cfg.Child("mapper");
  const auto options = mapunc::mapping::ParseMapperOptions(section);
  section.Finish();

  CameraSet set;
  std::string input = "synthetic rendered road (q90 JPEG)";
  if (args.Has("drive")) {
    std::string error;
    try {
      set = DriveSet(args.Get("drive"), args.Get("version", ""), args.Get("sample", ""),
                     options.bev.pose_tilt_window_s, &input, &error);
    } catch (const std::exception& e) {
      error = e.what();
    }
    if (set.cameras.empty()) {
      std::fprintf(stderr, "bench_mapper: %s\n", error.c_str());
      return 1;
    }
  } else if (args.Has("images")) {
    const std::string dir = args.Get("images");
    for (const auto& cal : mapunc::mapping::NuScenesRig()) {
      CameraFrame f;
      f.calibration = cal;
      std::ifstream in(dir + "/" + cal.channel + ".jpg", std::ios::binary);
      if (!in) {
        std::fprintf(stderr, "missing %s/%s.jpg\n", dir.c_str(), cal.channel.c_str());
        return 1;
      }
      f.jpeg.assign(std::istreambuf_iterator<char>(in), {});
      set.cameras.push_back(std::move(f));
    }
    input = "JPEGs from " + dir;
  } else {
    set = SyntheticSet();
  }
  size_t bytes = 0;
  for (const auto& c : set.cameras) bytes += c.jpeg.size();

  auto mapper = mapunc::mapping::CreateMapper(options);
  mapunc::VectorMap map;
  mapunc::mapping::MapReport rep;
  auto t0 = std::chrono::steady_clock::now();
  if (!mapper->Map(set, &map, &rep)) {
    std::fprintf(stderr, "mapper rejected the set\n");
    return 1;
  }
  const double first_ms = Ms(t0, std::chrono::steady_clock::now());  // includes lookup build

  std::vector<double> decode, total, st_decode, st_bev, st_extract, st_vec, st_fuse;
  size_t elements = 0;
  for (int it = 0; it < iterations; ++it) {
    t0 = std::chrono::steady_clock::now();
    for (const auto& c : set.cameras) {
      const cv::Mat buf(1, static_cast<int>(c.jpeg.size()), CV_8UC1,
                        const_cast<uint8_t*>(c.jpeg.data()));
      const cv::Mat img = cv::imdecode(buf, cv::IMREAD_COLOR);
      if (img.empty()) return 1;
    }
    decode.push_back(Ms(t0, std::chrono::steady_clock::now()));
    t0 = std::chrono::steady_clock::now();
    if (!mapper->Map(set, &map, &rep)) return 1;
    total.push_back(Ms(t0, std::chrono::steady_clock::now()));
    st_decode.push_back(rep.decode_ms);
    st_bev.push_back(rep.bev_ms);
    st_extract.push_back(rep.extract_ms);
    st_vec.push_back(rep.vectorize_ms);
    st_fuse.push_back(rep.fuse_ms);
    elements = map.elements.size();
  }
  const double d50 = Percentile(decode, 0.5), m50 = Percentile(total, 0.5);
  nlohmann::json j;
  j["input"] = input;
  j["jpeg_bytes_total"] = bytes;
  j["iterations"] = iterations;
  j["decode_reduction"] = options.bev.decode_reduction;
  j["threads"] = 1;
  j["decode_ms"] = {{"p50", d50}, {"p99", Percentile(decode, 0.99)}};
  j["map_ms"] = {{"p50", m50}, {"p99", Percentile(total, 0.99)}};
  j["ratio_to_decode"] = d50 > 0 ? m50 / d50 : 0.0;
  j["first_map_ms_with_lookup_build"] = first_ms;
  j["stages_ms_p50"] = {{"decode_reduced", Percentile(st_decode, 0.5)},
                        {"bev_sampling", Percentile(st_bev, 0.5)},
                        {"extraction", Percentile(st_extract, 0.5)},
                        {"vectorization", Percentile(st_vec, 0.5)},
                        {"streaming_fusion", Percentile(st_fuse, 0.5)}};
  j["elements"] = elements;
  const std::string text = j.dump(2);
  std::printf("%s\n", text.c_str());
  if (args.Has("json")) {
    std::ofstream out(args.Get("json"));
    out << text << "\n";
    if (!out) {
      std::fprintf(stderr, "cannot write %s\n", args.Get("json").c_str());
      return 1;
    }
  }
  return 0;
}

int main(int argc, char** argv) {
  return mapunc::RunOrReportFailure("bench_mapper", [&] { return Run(argc, argv); });
}
