// `mapunc map`: the mapper core run straight on a recorded drive (no DDS), at
// 10 Hz ticks per scene, writing the maps as a recording of mapunc/map (the
// same CDR bytes the service publishes), for fast offline evaluation.
#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "common/args.hpp"
#include "common/config_reader.hpp"
#include "common/repo_files.hpp"
#include "dds/adapters.hpp"
#include "dds/bag_io.hpp"
#include "dds/topic_registry.hpp"
#include "drive/nuscenes_drive.hpp"
#include "mapping/geometric_mapper.hpp"
#include "mapping/mapper_interface.hpp"
#include "mapping/mapper_options.hpp"
#include "recording/bag.hpp"
#include "tools/command_registry.hpp"
#include "tools/drive_camera_set.hpp"

namespace mapunc::tools {
namespace {

// The BEV (row 0 = front edge, column 0 = left edge) at 3x, the map's element means drawn on it.
cv::Mat DrawMapOnBev(const cv::Mat& gray, const VectorMap& map, double range_x_m,
                     double range_y_m) {
  constexpr int kScale = 3;
  cv::Mat img;
  cv::cvtColor(gray, img, cv::COLOR_GRAY2BGR);
  cv::resize(img, img, cv::Size(), kScale, kScale, cv::INTER_NEAREST);
  const double px_x = img.rows / range_x_m, px_y = img.cols / range_y_m;
  auto to_px = [&](const MapVertex& v) {
    return cv::Point(static_cast<int>((range_y_m / 2 - v.y) * px_y),
                     static_cast<int>((range_x_m / 2 - v.x) * px_x));
  };
  static const cv::Scalar kColour[kNumMapClasses] = {
      {0, 210, 255}, {255, 120, 0}, {0, 230, 0}, {160, 160, 160}};
  for (const MapElement& e : map.elements) {
    const auto& v = e.vertices;
    const size_t n = v.size();
    for (size_t i = 0; i + 1 < n + (e.closed ? 1 : 0); ++i)
      cv::line(img, to_px(v[i]), to_px(v[(i + 1) % n]), kColour[static_cast<int>(e.Label())], 2);
  }
  return img;
}

constexpr const char* kHelp =
    "usage: mapunc map --drive DIR [--version V] --out FILE [--config FILE] [--scene NAME]\n"
    "                  [--rate-hz R] [--no-streaming] [--no-object-mask]\n"
    "\n"
    "Runs the mapper on every scene of a drive in the nuScenes layout, without DDS, at\n"
    "R Hz ticks (default 10): each tick takes the nearest frame of each camera (within\n"
    "50 ms), maps it and stores the map as topic mapunc/map in FILE (a ROS 2 bag-layout\n"
    "SQLite recording, the service's CDR bytes). Streaming memory is reset per scene.\n"
    "\n"
    "options:\n"
    "  --drive DIR      dataroot of the drive\n"
    "  --version V      table version directory (default: the single v1.0-* under DIR)\n"
    "  --out FILE       recording to write (overwritten)\n"
    "  --config FILE    mapper configuration (default <repo>/configs/mapper.yaml, section "
    "mapper:)\n"
    "  --scene NAME     only this scene (repeatable)\n"
    "  --rate-hz R      tick rate (default 10)\n"
    "  --no-streaming   turn the streaming memory off\n"
    "  --no-object-mask do not give the mapper the drive's annotated boxes (with\n"
    "                   bev.object_mask on it masks them as it would the tracks topic's)\n"
    "  --bev-png DIR    also write the BEV image of every 20th map as PNG, the map drawn on\n"
    "                   it (x forward is up; divider yellow, crossing blue, boundary green)\n"
    "  --body-csv FILE  also write the body rotation found for every map (scene, stamp_ns,\n"
    "                   pitch_rad, roll_rad; 0 where none was found); needs\n"
    "                   bev.body_registration: true in the configuration\n";

int RunMap(int argc, char** argv) {
  Args args(argc, argv,
            {"drive", "version", "out", "config", "scene", "rate-hz", "bev-png", "body-csv"},
            {"no-streaming", "no-object-mask"});
  if (args.Help()) {
    std::printf("%s", kHelp);
    return 0;
  }
  const std::string root = args.Required("drive");
  const std::string out_path = args.Required("out");
  const std::string version =
      args.Has("version") ? args.Get("version") : drive::FindTableVersion(root);
  const double rate_hz = args.Double("rate-hz", 10.0);
  if (!(rate_hz > 0.0 && rate_hz <= 100.0)) throw ArgError("--rate-hz must be in (0, 100]");

  ConfigReader cfg =
      ConfigReader::FromFile(args.Get("config", ResolveRepoFile("configs/mapper.yaml")));
  ConfigReader section = cfg.Child("mapper");
  mapping::MapperOptions options = mapping::ParseMapperOptions(section);
  section.Finish();
  if (args.Has("no-streaming")) options.streaming.enabled = false;
  std::ofstream body_csv;
  if (args.Has("body-csv")) {
    if (!options.bev.body_registration)
      throw ArgError("--body-csv needs bev.body_registration: true in the configuration");
    body_csv.open(args.Get("body-csv"));
    if (!body_csv) throw ArgError("cannot write --body-csv " + args.Get("body-csv"));
    body_csv << "scene,stamp_ns,pitch_rad,roll_rad\n";
  }
  auto mapper = mapping::CreateMapper(options);

  const drive::NuScenesDrive drv = drive::NuScenesDrive::Load(root, version);
  const std::vector<const drive::SceneInfo*> scenes = drv.SelectScenes(args.All("scene"));
  BagWriter bag(out_path);
  dds::AddRegisteredTopic(bag, dds::kMapTopic);

  const int64_t step_ns = static_cast<int64_t>(1e9 / rate_hz);
  int64_t maps = 0, empty_ticks = 0, unreadable = 0, rejected = 0, elements = 0, write_fail = 0,
          masked = 0;
  std::array<int64_t, kNumMapClasses> by_class{};
  double map_ms = 0;
  uint32_t seq = 0;
  const auto t_all = std::chrono::steady_clock::now();
  size_t scene_no = 0;
  for (const drive::SceneInfo* scene_ptr : scenes) {
    const drive::SceneInfo& scene = *scene_ptr;
    ++scene_no;
    mapper->Reset();
    const drive::TrackResampler tracks(scene);
    int64_t scene_maps = 0;
    const auto t_scene = std::chrono::steady_clock::now();
    for (int64_t t = scene.start_ns(); t <= scene.end_ns(); t += step_ns) {
      mapping::CameraSet set = tools::CameraSetAt(
          scene, t, options.bev.pose_tilt_window_s, [&](const std::string& path) {
            ++unreadable;
            std::fprintf(stderr, "warning: %s: cannot read %s, skipped\n", scene.name.c_str(),
                         path.c_str());
          });
      // The drive's annotations stand in for the vehicle's tracks topic.
      if (!args.Has("no-object-mask")) set.tracked_objects = tools::TrackedObjectsAt(tracks, t);
      if (set.cameras.empty()) {
        ++empty_ticks;
        continue;
      }
      VectorMap map;
      mapping::MapReport report;
      const bool ok = mapper->Map(set, &map, &report);
      rejected += report.cameras_rejected;
      masked += report.objects_masked;
      for (const auto& r : report.rejected_reasons)
        std::fprintf(stderr, "warning: %s t=%lld: %s\n", scene.name.c_str(),
                     static_cast<long long>(t), r.c_str());
      map_ms += report.total_ms;
      if (body_csv.is_open())
        body_csv << scene.name << ',' << set.stamp_ns << ',' << report.body_pitch_rad << ','
                 << report.body_roll_rad << '\n';
      if (args.Has("bev-png") && maps % 20 == 0) {
        if (const auto* g = dynamic_cast<const mapping::GeometricMapper*>(mapper.get())) {
          std::filesystem::create_directories(args.Get("bev-png"));
          cv::imwrite(args.Get("bev-png") + "/bev_" + std::to_string(t) + ".png",
                      DrawMapOnBev(g->last_bev().gray, map, options.range_x_m, options.range_y_m));
        }
      }
      map.producer = "mapunc-map";
      msg::ProbVectorMap m;
      const dds::Status st = dds::ToMsg(map, ok, &m);
      m.header().seq(++seq);
      if (!st.ok()) {
        std::fprintf(stderr, "warning: %s t=%lld: map not written: %s\n", scene.name.c_str(),
                     static_cast<long long>(t), st.error().c_str());
        ++write_fail;
        continue;
      }
      if (!dds::WriteSample(bag, dds::kMapTopic, m, t)) ++write_fail;
      ++maps;
      ++scene_maps;
      elements += static_cast<int64_t>(map.elements.size());
      for (const MapElement& e : map.elements) ++by_class[static_cast<int>(e.Label())];
    }
    const double s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t_scene).count();
    std::printf("scene %zu/%zu %s (%s): %lld maps in %.1f s\n", scene_no, scenes.size(),
                scene.name.c_str(), scene.condition.c_str(), static_cast<long long>(scene_maps), s);
    std::fflush(stdout);
  }
  bag.Flush();
  const double total_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t_all).count();
  std::printf(
      "wrote %lld maps (%.1f elements/map, %.1f ms/map, %.1f tracked objects masked/map) to %s "
      "in %.1f s; ticks without cameras %lld, unreadable images %lld, rejected images %lld, "
      "write failures %lld\n",
      static_cast<long long>(maps), maps ? static_cast<double>(elements) / maps : 0.0,
      maps ? map_ms / maps : 0.0, maps ? static_cast<double>(masked) / maps : 0.0, out_path.c_str(),
      total_s, static_cast<long long>(empty_ticks), static_cast<long long>(unreadable),
      static_cast<long long>(rejected), static_cast<long long>(write_fail));
  std::printf("elements/map by class:");
  for (int c = 0; c < kNumMapClasses; ++c)
    std::printf(" %s %.2f", kMapClassNames[c],
                maps ? static_cast<double>(by_class[c]) / maps : 0.0);
  std::printf("\n");
  if (maps == 0 && unreadable == 0 && rejected == 0)
    std::fprintf(stderr,
                 "mapunc map: error: no map made: no tick of the %zu scene(s) had a camera image "
                 "(the drive has no camera frames): nothing to map\n",
                 scenes.size());
  else if (maps == 0)
    std::fprintf(stderr,
                 "mapunc map: error: no map made: every camera set was unreadable or rejected "
                 "(the warnings above say why)\n");
  return write_fail == 0 && maps > 0 ? 0 : 1;
}

RegisterCommand reg("map", "run the mapper offline on a drive, write maps as a recording", RunMap);

}  // namespace
}  // namespace mapunc::tools
