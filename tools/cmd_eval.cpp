// `mapunc eval map|prediction`: scores recorded maps or predictions against a drive's ground
// truth with the protocols of metrics/ (documented in docs/evaluation.md), prints a table and
// optionally writes the figures as JSON (the keys are a contract: acceptance checks read them).
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "common/args.hpp"
#include "common/log.hpp"
#include "drive/ground_truth_map.hpp"
#include "drive/track_resampler.hpp"
#include "metrics/map_evaluator.hpp"
#include "metrics/prediction_metrics.hpp"
#include "prediction/goal_predictor.hpp"
#include "tools/command_registry.hpp"
#include "tools/eval_inputs.hpp"

namespace mapunc::tools {
namespace {

constexpr const char* kHelp =
    "usage: mapunc eval map --drive DIR [--version V] --maps FILE [--json OUT]\n"
    "                       [--frames-jsonl OUT] [--vertices-csv OUT]\n"
    "       mapunc eval prediction --drive DIR [--version V] --predictions FILE [--json OUT]\n"
    "\n"
    "map: every map recorded on mapunc/map in FILE is compared with the drive's ground-truth\n"
    "  map at the map's ego pose: Chamfer AP per class at 0.5/1.0/1.5 m and mAP (MapTR\n"
    "  protocol), Laplace calibration of matched vertices (coverage of the central 50 %/90 %\n"
    "  intervals, NLL), the mean score of elements that match the ground truth at 1.0 m and\n"
    "  of those that match none, and mean b by distance band, condition and class. A drive\n"
    "  without a map expansion for its location (a real drive without one) has nothing to\n"
    "  score: the command stops with an error and writes nothing.\n"
    "prediction: every prediction on mapunc/predictions in FILE, for agents with a full 2 s\n"
    "  history and 3 s future in the drive, against the drive's 10 Hz tracks (the ego: track id\n"
    "  4294967295, against its poses): minADE, minFDE, MR (2.0 m), HiVT's convention.\n"
    "\n"
    "options:\n"
    "  --drive DIR          dataroot of the drive (nuScenes layout)\n"
    "  --version V          table directory under DIR (default: the only one there)\n"
    "  --maps FILE          recording with mapunc/map (a bag file or a directory holding one)\n"
    "  --predictions FILE   recording with mapunc/predictions\n"
    "  --json OUT           also write the figures as JSON to OUT\n"
    "  --frames-jsonl OUT   map: also write every scored frame (ground truth and predicted\n"
    "                       elements, ego frame) as one JSON line each, for diagnosis\n"
    "  --vertices-csv OUT   map: also write every calibrated vertex (map stamp, class, condition,\n"
    "                       vertex index, truth, mu, b) as one CSV row, to diagnose the b model\n"
    "See docs/evaluation.md for the protocols and the JSON keys.\n";

void WriteJson(const std::string& path, const nlohmann::json& j) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write '" + path + "'");
  out << j.dump(2) << "\n";
  if (!out) throw std::runtime_error("failed writing '" + path + "'");
}

// The diagnostics file an option names, opened for writing; not open without the option.
std::ofstream OpenDiagnostics(const Args& args, const char* option) {
  std::ofstream out;
  if (!args.Has(option)) return out;
  out.open(args.Get(option));
  if (!out) throw std::runtime_error("cannot write '" + args.Get(option) + "'");
  return out;
}

// A diagnostics file cut short (disk full) must not pass for a whole one.
void CheckWritten(std::ofstream& out, const Args& args, const char* option) {
  if (!out.is_open()) return;
  out.flush();
  if (!out) throw std::runtime_error("failed writing '" + args.Get(option) + "'");
}

nlohmann::json ElementsJson(const std::vector<MapElement>& elements) {
  nlohmann::json list = nlohmann::json::array();
  for (const MapElement& e : elements) {
    nlohmann::json pts = nlohmann::json::array();
    for (const auto& v : e.vertices) pts.push_back({v.x, v.y, v.b_x, v.b_y});
    list.push_back({{"class", kMapClassNames[static_cast<int>(e.Label())]},
                    {"confidence", metrics::ElementConfidence(e)},
                    {"closed", e.closed},
                    {"points", pts}});
  }
  return list;
}

// One scored frame for offline diagnosis (--frames-jsonl): what was predicted next to what
// the ground truth holds, both in the map's ego frame.
nlohmann::json FrameJson(const VectorMap& map, const std::vector<MapElement>& gt,
                         const std::string& condition) {
  return {{"stamp_ns", map.stamp_ns},
          {"condition", condition},
          {"gt", ElementsJson(gt)},
          {"pred", ElementsJson(map.elements)}};
}

int EvalMap(const Args& args) {
  const std::string dataroot = args.Required("drive");
  const auto drive = drive::NuScenesDrive::Load(
      dataroot, eval_inputs::ResolveVersion(dataroot, args.Get("version")));
  const std::string maps_path = eval_inputs::ResolveBagPath(args.Required("maps"));
  BagReader bag(maps_path);
  eval_inputs::ExpansionCache expansions(drive);

  dds::ReadCounts counts;
  const std::vector<eval_inputs::RecordedMap> recorded =
      eval_inputs::ReadRecordedMaps(bag, &counts);
  // Without a map expansion there is no ground truth: say so before any output is written,
  // rather than score a part of the drive or leave a partial file behind.
  for (const auto& r : recorded) {
    const drive::SceneInfo* scene = eval_inputs::SceneAt(drive, r.map.stamp_ns);
    if (scene && !expansions.Has(scene->location))
      throw std::runtime_error("no map expansion for location " + scene->location +
                               ": nothing to score (" + drive.MapExpansionPath(scene->location) +
                               " does not exist)");
  }
  metrics::MapEvalOptions eval_options;
  std::ofstream vertices_out = OpenDiagnostics(args, "vertices-csv");
  if (vertices_out.is_open()) {
    vertices_out << "stamp_ns,class,condition,index,count,truth_x,truth_y,mu_x,mu_y,b_x,b_y\n";
    eval_options.on_calibrated_vertex = [&vertices_out](const metrics::CalibratedVertex& v) {
      vertices_out << v.stamp_ns << ',' << kMapClassNames[static_cast<int>(v.cls)] << ','
                   << *v.condition << ',' << v.index << ',' << v.count << ',' << v.truth.x() << ','
                   << v.truth.y() << ',' << v.predicted->x << ',' << v.predicted->y << ','
                   << v.predicted->b_x << ',' << v.predicted->b_y << '\n';
    };
  }
  metrics::MapEvaluator evaluator(eval_options);
  std::ofstream frames_out = OpenDiagnostics(args, "frames-jsonl");
  int64_t frames = 0, outside = 0, invalid_flag = 0, gt_failed = 0, pose_mismatch = 0;
  std::map<std::string, int64_t> frames_by_condition;
  for (const auto& [map, valid] : recorded) {
    const drive::SceneInfo* scene = eval_inputs::SceneAt(drive, map.stamp_ns);
    if (!scene) {
      ++outside;
      continue;
    }
    if (!valid) ++invalid_flag;  // still scored: it is what consumers received
    // The ground truth is taken at the pose the map claims; say so when that pose is not the
    // drive's own ego pose at the map's stamp (the map would then be scored in a wrong frame).
    const Pose2 drive_pose = scene->EgoPoseAt(map.stamp_ns).Planar();
    if (std::hypot(drive_pose.x - map.ego_pose.x, drive_pose.y - map.ego_pose.y) > 0.1 ||
        std::abs(WrapAngle(drive_pose.yaw - map.ego_pose.yaw)) > 0.01)
      ++pose_mismatch;
    drive::GtOptions gt_options;
    gt_options.range_x_m = map.range_x_m;
    gt_options.range_y_m = map.range_y_m;
    // Dense ground truth so resampling for AP and vertex correspondence follow the true
    // geometry rather than a 20-vertex approximation of it.
    gt_options.num_vertices = 100;
    std::vector<MapElement> gt;
    try {
      gt = drive::ExtractGroundTruth(expansions.Get(scene->location), map.ego_pose, gt_options);
    } catch (const std::exception& e) {
      // A ground truth that cannot be built is the drive's fault, not the map's: report it,
      // count it and leave the frame out rather than score the map against nothing.
      if (gt_failed++ == 0)
        LOG_WARN("eval", "ground truth at map " << map.stamp_ns << " (ego " << map.ego_pose.x
                                                << ", " << map.ego_pose.y
                                                << ") failed: " << e.what());
      continue;
    }
    evaluator.AddFrame(map, gt, scene->condition);
    if (frames_out.is_open()) frames_out << FrameJson(map, gt, scene->condition).dump() << "\n";
    ++frames;
    ++frames_by_condition[scene->condition];
  }
  CheckWritten(vertices_out, args, "vertices-csv");
  CheckWritten(frames_out, args, "frames-jsonl");
  const int64_t undecodable = counts.undecodable;
  if (undecodable > 0)
    LOG_WARN("eval",
             undecodable << " map messages in " << maps_path << " did not decode (skipped)");
  if (counts.rejected > 0)
    LOG_WARN("eval", counts.rejected << " map messages in " << maps_path
                                     << " were rejected (skipped), first: " << counts.first_error);
  if (outside > 0)
    LOG_WARN("eval", outside << " maps fall outside every scene of the drive (skipped)");
  if (pose_mismatch > 0)
    LOG_WARN("eval", pose_mismatch << " maps carry an ego pose more than 0.1 m / 0.01 rad from "
                                      "the drive's ego pose at their stamp");
  if (gt_failed > 0)
    LOG_WARN("eval", gt_failed << " maps skipped: their ground truth could not be extracted");
  if (frames == 0) throw std::runtime_error("no map of " + maps_path + " could be scored");

  const metrics::MapEvalReport report = evaluator.Report();
  std::printf("%s", metrics::FormatTable(report).c_str());
  std::printf(
      "\n%lld maps scored (%lld flagged invalid), %lld undecodable, %lld rejected, %lld outside "
      "the drive, %lld without ground truth\n",
      static_cast<long long>(frames), static_cast<long long>(invalid_flag),
      static_cast<long long>(undecodable), static_cast<long long>(counts.rejected),
      static_cast<long long>(outside), static_cast<long long>(gt_failed));
  if (args.Has("json")) {
    nlohmann::json j = metrics::ToJson(report);
    j["maps_scored"] = frames;
    j["maps_flagged_invalid"] = invalid_flag;
    j["maps_undecodable"] = undecodable;
    j["maps_rejected"] = counts.rejected;
    j["maps_outside_drive"] = outside;
    j["maps_ground_truth_failed"] = gt_failed;
    j["maps_pose_mismatch"] = pose_mismatch;
    j["frames_by_condition"] = frames_by_condition;
    j["drive"] = dataroot;
    j["maps_file"] = maps_path;
    WriteJson(args.Get("json"), j);
  }
  return 0;
}

// Ground truth of one scene at arbitrary times, for agents and the ego.
class SceneTruth {
 public:
  explicit SceneTruth(const drive::SceneInfo& scene) : scene_(scene), resampler_(scene) {
    const auto& ticks = resampler_.TickStamps();
    first_ns_ = ticks.empty() ? scene.start_ns() : ticks.front();
    last_ns_ = ticks.empty() ? scene.end_ns() : ticks.back();
  }

  // The agent's (or the ego's) true positions at t0 + k step, k = 1..future_steps, if it exists
  // over the whole window from t0 - (history_steps - 1) step; its class in *cls.
  std::optional<std::vector<Eigen::Vector2d>> Future(uint32_t id, bool is_ego, int64_t t0,
                                                     int64_t step, int history_steps,
                                                     int future_steps, AgentClass* cls) {
    const int64_t t_first = t0 - (history_steps - 1) * step, t_last = t0 + future_steps * step;
    if (t_first < first_ns_ || t_last > last_ns_) return std::nullopt;
    std::vector<Eigen::Vector2d> future;
    if (is_ego) {
      *cls = AgentClass::kVehicle;
      for (int k = 1; k <= future_steps; ++k) {
        const auto t = resampler_.EgoAt(t0 + k * step).pose.translation;
        future.emplace_back(t.x(), t.y());
      }
      return future;
    }
    // Tracks exist on one contiguous span (first to last annotation), so presence at both
    // ends of the window means presence throughout.
    if (!Find(id, t_first)) return std::nullopt;
    for (int k = 1; k <= future_steps; ++k) {
      const auto state = Find(id, t0 + k * step);
      if (!state) return std::nullopt;
      *cls = state->cls;
      future.emplace_back(state->x_m, state->y_m);
    }
    return future;
  }

 private:
  std::optional<AgentState> Find(uint32_t id, int64_t t) {
    auto it = cache_.find(t);
    if (it == cache_.end()) {
      if (cache_.size() > 4096) cache_.clear();
      it = cache_.emplace(t, resampler_.TracksAt(t)).first;
    }
    for (const auto& a : it->second.agents)
      if (a.id == id) return a;
    return std::nullopt;
  }

  const drive::SceneInfo& scene_;
  drive::TrackResampler resampler_;
  int64_t first_ns_ = 0, last_ns_ = 0;
  std::map<int64_t, TrackedObjects> cache_;
};

int EvalPrediction(const Args& args) {
  constexpr int kHistorySteps = 20, kFutureSteps = 30;
  const std::string dataroot = args.Required("drive");
  const auto drive = drive::NuScenesDrive::Load(
      dataroot, eval_inputs::ResolveVersion(dataroot, args.Get("version")));
  const std::string path = eval_inputs::ResolveBagPath(args.Required("predictions"));
  BagReader bag(path);

  std::map<const drive::SceneInfo*, std::unique_ptr<SceneTruth>> truths;
  metrics::PredictionScorer scorer;
  int64_t messages = 0, outside = 0, not_eligible = 0, bad_step = 0;
  dds::ReadCounts counts;
  const std::vector<PredictionSet> sets =
      dds::ReadPredictions(bag, dds::kPredictionsTopic, &counts);
  for (const PredictionSet& set : sets) {
    ++messages;
    const drive::SceneInfo* scene = eval_inputs::SceneAt(drive, set.stamp_ns);
    if (!scene) {
      ++outside;
      continue;
    }
    const int64_t step_ns = static_cast<int64_t>(std::llround(set.step_s * 1e9));
    if (step_ns <= 0) {
      ++bad_step;
      continue;
    }
    auto& truth = truths[scene];
    if (!truth) truth = std::make_unique<SceneTruth>(*scene);
    for (AgentPrediction agent : set.agents) {
      const bool is_ego = agent.agent_id == prediction::kEgoTrackId;
      AgentClass cls = agent.cls;
      const auto future = truth->Future(agent.agent_id, is_ego, set.stamp_ns, step_ns,
                                        kHistorySteps, kFutureSteps, &cls);
      if (!future) {
        ++not_eligible;
        continue;
      }
      agent.cls = cls;                           // score by the true class
      (void)scorer.Add(agent, *future, is_ego);  // unscorable ones are counted by the scorer
    }
  }
  const int64_t undecodable = counts.undecodable;
  if (undecodable > 0)
    LOG_WARN("eval",
             undecodable << " prediction messages in " << path << " did not decode (skipped)");
  if (counts.rejected > 0)
    LOG_WARN("eval", counts.rejected << " prediction messages in " << path
                                     << " were rejected (skipped), first: " << counts.first_error);
  if (messages == 0) throw std::runtime_error("no prediction message in " + path);

  const metrics::PredictionReport report = scorer.Report();
  std::printf("%s", metrics::FormatTable(report).c_str());
  std::printf(
      "\n%lld messages, %lld outside the drive, %lld agent predictions without a full "
      "2 s history + 3 s future (not scored)\n",
      static_cast<long long>(messages), static_cast<long long>(outside),
      static_cast<long long>(not_eligible));
  if (args.Has("json")) {
    nlohmann::json j = metrics::ToJson(report);
    j["messages"] = messages;
    j["messages_undecodable"] = undecodable;
    j["messages_rejected"] = counts.rejected;
    j["messages_outside_drive"] = outside;
    j["messages_bad_step"] = bad_step;
    j["agents_not_eligible"] = not_eligible;
    j["drive"] = dataroot;
    j["predictions_file"] = path;
    WriteJson(args.Get("json"), j);
  }
  return 0;
}

int RunEval(int argc, char** argv) {
  if (argc < 2 || std::string(argv[1]) == "--help" || std::string(argv[1]) == "-h") {
    std::printf("%s", kHelp);
    return argc < 2 ? 2 : 0;
  }
  const std::string what = argv[1];
  if (what == "map") {
    Args args(argc - 1, argv + 1,
              {"drive", "version", "maps", "json", "frames-jsonl", "vertices-csv"}, {});
    if (args.Help()) return std::printf("%s", kHelp), 0;
    return EvalMap(args);
  }
  if (what == "prediction") {
    Args args(argc - 1, argv + 1, {"drive", "version", "predictions", "json"}, {});
    if (args.Help()) return std::printf("%s", kHelp), 0;
    return EvalPrediction(args);
  }
  std::fprintf(stderr, "mapunc eval: unknown target '%s' (map or prediction)\n%s", what.c_str(),
               kHelp);
  return 2;
}

RegisterCommand reg("eval", "score recorded maps or predictions against a drive's ground truth",
                    RunEval);

}  // namespace
}  // namespace mapunc::tools
