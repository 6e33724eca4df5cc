// `mapunc viz map`: bird's-eye-view figures like the paper's — the ground-truth map and the
// predicted map side by side in class colours, 1-sigma ellipses at predicted vertices, the ego
// box, optionally the six camera images beside them. Drawing lives in viz/ so other figures
// (predicted trajectories) reuse it.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <vector>

#include "common/args.hpp"
#include "common/log.hpp"
#include "drive/ground_truth_map.hpp"
#include "metrics/map_evaluator.hpp"
#include "tools/command_registry.hpp"
#include "tools/eval_inputs.hpp"
#include "viz/bev_canvas.hpp"
#include "viz/map_panel.hpp"

namespace mapunc::tools {
namespace {

constexpr const char* kHelp =
    "usage: mapunc viz map --drive DIR [--version V] --maps FILE --out DIR\n"
    "                      [--frames N | --stamp NS] [--cameras] [--px-per-m S]\n"
    "\n"
    "Draws recorded maps (topic mapunc/map in FILE) next to the drive's ground truth as PNG\n"
    "files OUT/map_<stamp_ns>.png (without a map expansion for the drive's location, as on a\n"
    "real drive without one: the prediction alone, with the cameras if asked): boundary\n"
    "green, divider yellow, crossing blue, centerline grey; filled ellipses of one standard\n"
    "deviation (sigma = sqrt(2) b per axis) at every predicted vertex; less confident\n"
    "elements lighter; the ground truth as thin grey lines under the prediction and the\n"
    "frame's mAP in the title; the ego box at the centre (x forward is up); axes in metres,\n"
    "grid lines every 10 m, a 10 m scale bar, the legend beside the map.\n"
    "\n"
    "options:\n"
    "  --drive DIR      dataroot of the drive (nuScenes layout)\n"
    "  --version V      table directory under DIR (default: the only one there)\n"
    "  --maps FILE      recording with mapunc/map (a bag file or a directory holding one)\n"
    "  --out DIR        output directory (created)\n"
    "  --frames N       N maps spread evenly over the recording (default 4)\n"
    "  --stamp NS       the map nearest to this stamp instead\n"
    "  --cameras        add the six camera images nearest in time\n"
    "  --px-per-m S     scale of the BEV panels (default 12)\n";

// mAP of one frame (MapTR protocol, as `mapunc eval map`), for the panel's title.
double FrameMeanAp(const VectorMap& map, const std::vector<MapElement>& truth,
                   const std::string& condition) {
  metrics::MapEvaluator evaluator;
  evaluator.AddFrame(map, truth, condition);
  return evaluator.Report().ap.map;
}

cv::Mat Cameras(const drive::SceneInfo& scene, int64_t stamp_ns, int tile_height) {
  const drive::CameraSet set = scene.NearestCameraSet(stamp_ns, 100'000'000);
  std::vector<cv::Mat> images(6);
  for (int c = 0; c < 6; ++c) {
    if (set.frame_index[c] < 0) continue;
    const auto& frame = scene.camera_frames[set.frame_index[c]];
    images[c] = cv::imread(frame.image_path, cv::IMREAD_COLOR);
    if (images[c].empty())
      LOG_WARN("viz", "cannot read image " << frame.image_path << " (skipped)");
  }
  return viz::CameraMosaic(images, tile_height);
}

int VizMap(const Args& args) {
  const std::string dataroot = args.Required("drive");
  const auto drive = drive::NuScenesDrive::Load(
      dataroot, eval_inputs::ResolveVersion(dataroot, args.Get("version")));
  const std::string maps_path = eval_inputs::ResolveBagPath(args.Required("maps"));
  const std::string out_dir = args.Required("out");
  if (args.Has("frames") && args.Has("stamp"))
    throw ArgError("--frames and --stamp exclude each other");
  BagReader bag(maps_path);
  dds::ReadCounts counts;
  std::vector<VectorMap> maps;
  for (auto& r : eval_inputs::ReadRecordedMaps(bag, &counts)) maps.push_back(std::move(r.map));
  if (counts.undecodable + counts.rejected > 0)
    LOG_WARN("viz", counts.undecodable + counts.rejected << " map messages skipped "
                                                         << counts.first_error);
  if (maps.empty())
    throw std::runtime_error("no map on " + std::string(dds::kMapTopic) + " in " + maps_path);

  std::vector<size_t> chosen;
  if (args.Has("stamp")) {
    const int64_t stamp = std::stoll(args.Get("stamp"));
    size_t best = 0;
    for (size_t i = 1; i < maps.size(); ++i)
      if (std::llabs(maps[i].stamp_ns - stamp) < std::llabs(maps[best].stamp_ns - stamp)) best = i;
    chosen.push_back(best);
  } else {
    const int n = std::max(1, args.Int("frames", 4));
    for (int k = 0; k < n && k < static_cast<int>(maps.size()); ++k)
      chosen.push_back(n == 1 ? maps.size() / 2 : (maps.size() - 1) * k / (n - 1));
    chosen.erase(std::unique(chosen.begin(), chosen.end()), chosen.end());
  }

  std::filesystem::create_directories(out_dir);
  eval_inputs::ExpansionCache expansions(drive);
  for (size_t i : chosen) {
    const VectorMap& map = maps[i];
    const drive::SceneInfo* scene = eval_inputs::SceneAt(drive, map.stamp_ns);
    if (!scene) {
      LOG_WARN("viz",
               "map at " << map.stamp_ns << " is outside every scene of the drive (skipped)");
      continue;
    }
    viz::BevView view;
    view.range_x_m = map.range_x_m;
    view.range_y_m = map.range_y_m;
    view.px_per_m = args.Double("px-per-m", 12.0);
    const std::string when = scene->name + " " + scene->condition;
    std::vector<cv::Mat> panels;
    std::string truth_note;
    if (expansions.Has(scene->location)) {
      drive::GtOptions gt_options;
      gt_options.range_x_m = map.range_x_m;
      gt_options.range_y_m = map.range_y_m;
      gt_options.num_vertices = 100;
      const auto gt =
          drive::ExtractGroundTruth(expansions.Get(scene->location), map.ego_pose, gt_options);
      char ap[64];
      std::snprintf(ap, sizeof(ap), "frame mAP %.3f", FrameMeanAp(map, gt, scene->condition));
      panels.push_back(viz::MapPanel(gt, nullptr, view, "ground truth\n" + when, false));
      panels.push_back(viz::MapPanel(map.elements, &gt, view,
                                     std::string("predicted, ") + ap + "\n" + when, true));
      truth_note = std::to_string(gt.size()) + " ground-truth elements, " + ap;
    } else {
      // A real drive without a map expansion: the prediction and the cameras, no truth panel.
      panels.push_back(
          viz::MapPanel(map.elements, nullptr, view, "predicted (no ground truth)\n" + when, true));
      truth_note = "no ground truth: no map expansion for location " + scene->location;
    }
    if (args.Has("cameras")) panels.push_back(Cameras(*scene, map.stamp_ns, panels[0].rows / 2));
    const std::string path = out_dir + "/map_" + std::to_string(map.stamp_ns) + ".png";
    if (!cv::imwrite(path, viz::SideBySide(panels)))
      throw std::runtime_error("cannot write '" + path + "'");
    std::printf("%s  (%zu predicted elements, %s)\n", path.c_str(), map.elements.size(),
                truth_note.c_str());
  }
  return 0;
}

int RunViz(int argc, char** argv) {
  if (argc < 2 || std::string(argv[1]) == "--help" || std::string(argv[1]) == "-h") {
    std::printf("%s", kHelp);
    return argc < 2 ? 2 : 0;
  }
  const std::string what = argv[1];
  if (what != "map") {
    std::fprintf(stderr, "mapunc viz: unknown figure '%s' (map)\n%s", what.c_str(), kHelp);
    return 2;
  }
  Args args(argc - 1, argv + 1, {"drive", "version", "maps", "out", "frames", "stamp", "px-per-m"},
            {"cameras"});
  if (args.Help()) return std::printf("%s", kHelp), 0;
  return VizMap(args);
}

RegisterCommand reg("viz",
                    "draw BEV figures of recorded maps (against the ground truth where known)",
                    RunViz);

}  // namespace
}  // namespace mapunc::tools
