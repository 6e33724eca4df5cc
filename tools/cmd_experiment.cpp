// `mapunc experiment uncertainty`: does the map's uncertainty help prediction?
// Runs the mapper core and the service's prediction engine offline (no DDS) on a drive
// and scores these rows on the same agents at the same times; every row is the shipped
// predictor (prediction/prediction_engine.hpp) with one input changed:
//   gt_map                the ground-truth map (b = 0)
//   no_map                no map at all (the kinematic candidates only)
//   perturbed_no_unc      the ground-truth map with known, seeded errors, b treated as zero
//   perturbed_oracle_unc  the same perturbed map with b = the true scale of each error
//   online_no_unc         the online maps with b treated as zero (use_map_uncertainty: false)
//   online_unc            the same online maps with their b
//   constant_velocity
// Rows a drive cannot give are left out, and the output says why: the online rows need
// camera images (or --maps), the ground-truth and perturbed rows the map expansion.
// The drive is mapped once; both online rows read the very same maps.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <unordered_map>
#include <unordered_set>
#include <utility>
#include <vector>

#include "common/args.hpp"
#include "common/config_reader.hpp"
#include "common/log.hpp"
#include "common/repo_files.hpp"
#include "drive/ground_truth_map.hpp"
#include "drive/map_expansion.hpp"
#include "drive/nuscenes_drive.hpp"
#include "drive/track_resampler.hpp"
#include "mapping/mapper_interface.hpp"
#include "mapping/mapper_options.hpp"
#include "metrics/prediction_metrics.hpp"
#include "prediction/agent_history.hpp"
#include "prediction/candidate_paths.hpp"
#include "prediction/ego_agent.hpp"
#include "prediction/goal_predictor.hpp"
#include "prediction/map_context.hpp"
#include "prediction/map_perturbation.hpp"
#include "prediction/motion_state.hpp"
#include "prediction/prediction_engine.hpp"
#include "prediction/predictor_options.hpp"
#include "tools/command_registry.hpp"
#include "tools/drive_camera_set.hpp"
#include "tools/eval_inputs.hpp"

namespace mapunc::tools {
namespace {

constexpr const char* kHelp =
    "usage: mapunc experiment uncertainty --drive DIR [--version V] [--json OUT]\n"
    "                                     [--config FILE] [--mapper-config FILE] [--scene NAME]\n"
    "                                     [--perturbation-config FILE]\n"
    "\n"
    "Maps every 10 Hz tick of the drive with the mapper core, then predicts the ego and every\n"
    "agent with a full 2 s history and 3 s future through the predictor service's engine (no\n"
    "DDS), each row the shipped predictor with one input changed: gt_map (the ground-truth\n"
    "map, b = 0), no_map (no map), perturbed_no_unc / perturbed_oracle_unc (the ground-truth\n"
    "map with seeded errors, b = 0 / b = the true scale of each error; `draws` independent\n"
    "perturbations of every tick, pooled), online_no_unc (the\n"
    "online map, b treated as zero), online_unc (the same map with its b), and\n"
    "constant_velocity. Rows the drive cannot give (no camera images: online_*; no map\n"
    "expansion: gt_map, perturbed_*) are left out and the output says why. Prints minADE /\n"
    "minFDE / MR (best mode by final displacement, miss > 2 m) with the change against\n"
    "online_no_unc (no_map without it), for the ego (the headline, as in the paper) and for\n"
    "the tracked agents.\n"
    "\n"
    "  --drive DIR          dataroot (nuScenes layout)\n"
    "  --version V          table directory (default: the single v1.0-* under DIR)\n"
    "  --json OUT           rows.<row>.{minADE,minFDE,MR,count} (ego, the headline),\n"
    "                       agents.<row>.* (tracked agents), by_scene.<scene>.{rows,agents}\n"
    "                       (each scene alone), omitted.<row> (why a row is missing),\n"
    "                       predictor.{config,mode_selection}, plus counts\n"
    "  --config FILE        predictor configuration (default <repo>/configs/predictor.yaml)\n"
    "  --mapper-config FILE mapper configuration (default <repo>/configs/mapper.yaml)\n"
    "  --perturbation-config FILE  the perturbed rows' errors (default\n"
    "                       <repo>/configs/map_perturbation.yaml)\n"
    "  --scene NAME         only this scene (repeatable)\n"
    "  --maps FILE          use maps recorded by `mapunc map` instead of mapping here (the\n"
    "                       newest map at or before each tick, within 100 ms): for quick\n"
    "                       iterations; the reported figures come from the default path\n"
    "  --no-online          leave the online rows out (no mapping: quick runs of the others)\n"
    "  --samples FILE       diagnostics: one JSON line per scored vehicle sample (errors of\n"
    "                       every row, its chosen goals and lane paths' priors, the map near\n"
    "                       its true future; perturbation draw 0) and per tick the online\n"
    "                       map's divider/boundary vertices with b and their error to the\n"
    "                       ground truth\n";

enum Row {
  kGtMap,
  kNoMap,
  kPerturbedNoUnc,
  kPerturbedOracleUnc,
  kOnlineNoUnc,
  kOnlineUnc,
  kConstantVelocity,
  kNumRows
};
const char* const kRows[kNumRows] = {
    "gt_map",        "no_map",     "perturbed_no_unc", "perturbed_oracle_unc",
    "online_no_unc", "online_unc", "constant_velocity"};
// The rows predicted by an engine (constant velocity is not).
constexpr int kNumEngineRows = kConstantVelocity;

// The online map at one tick, or none when no camera could be used.
bool MapTick(const drive::SceneInfo& scene, const drive::TrackResampler& tracks, int64_t t,
             double tilt_window_s, mapping::MapperInterface* mapper, VectorMap* map,
             int64_t* unreadable) {
  mapping::CameraSet set = tools::CameraSetAt(scene, t, tilt_window_s,
                                              [unreadable](const std::string&) { ++*unreadable; });
  set.tracked_objects = tools::TrackedObjectsAt(tracks, t);  // the vehicle's tracks topic
  if (set.cameras.empty()) return false;
  mapping::MapReport report;
  return mapper->Map(set, map, &report);
}

// Diagnostics (--samples): the map near a point, brute force.
struct NearLane {
  double dist = 1e9, sigma = 0.0, conf = 0.0;
};
NearLane NearestLane(const prediction::MapContext& ctx, const Eigen::Vector2d& g, double heading) {
  NearLane best;
  const Eigen::Vector2d h(std::cos(heading), std::sin(heading));
  for (const auto& lane : ctx.lanes())
    for (size_t k = 0; k + 1 < lane.pts.size(); ++k) {
      const Eigen::Vector2d a = lane.pts[k].p, d = lane.pts[k + 1].p - a;
      const double l2 = d.squaredNorm();
      if (l2 < 1e-9 || d.dot(h) < std::cos(0.9) * std::sqrt(l2)) continue;
      const double w = std::clamp((g - a).dot(d) / l2, 0.0, 1.0);
      const double dist = (a + w * d - g).norm();
      if (dist < best.dist) {
        const Eigen::Vector2d u = d / std::sqrt(l2);
        const prediction::Cov2 c = lane.pts[k].cov.Scaled(1.0 - w) + lane.pts[k + 1].cov.Scaled(w);
        best = {dist, std::sqrt(std::max(0.0, c.Along(-u.y(), u.x()))), lane.confidence};
      }
    }
  return best;
}
NearLane NearestBoundary(const prediction::MapContext& ctx, const Eigen::Vector2d& g) {
  NearLane best;
  for (const auto& sg : ctx.segments()) {
    const double along = std::clamp((g - sg.a).dot(sg.unit), 0.0, sg.length);
    const double dist = (sg.a + along * sg.unit - g).norm();
    if (dist < best.dist) {
      const double w = sg.length > 0.0 ? along / sg.length : 0.0;
      best = {dist, std::sqrt(std::max(0.0, (1.0 - w) * sg.var_n_a + w * sg.var_n_b)),
              sg.confidence};
    }
  }
  return best;
}
// Error vector from global point g to the nearest point of any element of class c in `gt`
// (global frame); false without such an element.
bool ErrorToTruth(const VectorMap& gt, MapClass c, const Eigen::Vector2d& g, Eigen::Vector2d* err) {
  const Pose2& e = gt.ego_pose;
  const double cs = std::cos(e.yaw), sn = std::sin(e.yaw);
  double best = 1e18;
  for (const MapElement& el : gt.elements) {
    if (el.Label() != c) continue;
    for (size_t k = 0; k + 1 < el.vertices.size(); ++k) {
      const auto& va = el.vertices[k];
      const auto& vb = el.vertices[k + 1];
      const Eigen::Vector2d a(e.x + cs * va.x - sn * va.y, e.y + sn * va.x + cs * va.y);
      const Eigen::Vector2d b(e.x + cs * vb.x - sn * vb.y, e.y + sn * vb.x + cs * vb.y);
      const Eigen::Vector2d d = b - a;
      const double l2 = d.squaredNorm();
      const double w = l2 > 0.0 ? std::clamp((g - a).dot(d) / l2, 0.0, 1.0) : 0.0;
      const Eigen::Vector2d q = a + w * d;
      if ((q - g).squaredNorm() < best) best = (q - g).squaredNorm(), *err = g - q;
    }
  }
  return best < 1e17;
}

double Change(double v, double ref) { return ref > 0.0 ? 100.0 * (v - ref) / ref : 0.0; }

using RowSummaries = metrics::DisplacementSummary[kNumRows];

void PrintTable(const char* title, const RowSummaries& rows, const bool (&present)[kNumRows],
                int ref_row) {
  const auto& ref = rows[ref_row];
  std::printf("\n%s (count %lld)\n", title, static_cast<long long>(rows[kNoMap].count));
  std::printf("  %-20s %9s %8s %9s %8s %7s %8s\n", "row", "minADE", "(%)", "minFDE", "(%)", "MR",
              "(%)");
  for (int r = 0; r < kNumRows; ++r) {
    if (!present[r]) continue;
    const auto& s = rows[r];
    std::printf("  %-20s %9.4f %+7.1f%% %9.4f %+7.1f%% %7.4f %+7.1f%%\n", kRows[r], s.min_ade,
                Change(s.min_ade, ref.min_ade), s.min_fde, Change(s.min_fde, ref.min_fde),
                s.miss_rate, Change(s.miss_rate, ref.miss_rate));
  }
}

nlohmann::json RowsJson(const RowSummaries& rows, const bool (&present)[kNumRows]) {
  nlohmann::json j = nlohmann::json::object();
  for (int r = 0; r < kNumRows; ++r) {
    if (!present[r]) continue;
    j[kRows[r]]["minADE"] = rows[r].min_ade;
    j[kRows[r]]["minFDE"] = rows[r].min_fde;
    j[kRows[r]]["MR"] = rows[r].miss_rate;
    j[kRows[r]]["count"] = rows[r].count;
  }
  return j;
}

// The scorers of every row, ego and tracked agents apart.
struct RowScorers {
  metrics::PredictionScorer ego[kNumRows], agents[kNumRows];
  void Add(int row, const AgentPrediction& p, const std::vector<Eigen::Vector2d>& truth,
           bool is_ego) {
    (void)(is_ego ? ego[row] : agents[row]).Add(p, truth, is_ego);
  }
  void Summaries(RowSummaries* ego_rows, RowSummaries* agent_rows) const {
    for (int r = 0; r < kNumRows; ++r) {
      (*ego_rows)[r] = ego[r].Report().ego;
      (*agent_rows)[r] = agents[r].Report().overall;
    }
  }
};

// One line per scene and group: minFDE / MR of every row.
void PrintPerScene(const std::vector<std::pair<std::string, RowScorers>>& per_scene,
                   const bool (&present)[kNumRows]) {
  std::printf("\nper scene, minFDE / MR:\n  %-28s", "scene");
  for (int r = 0; r < kNumRows; ++r)
    if (present[r]) std::printf(" %20s", kRows[r]);
  std::printf("\n");
  for (const auto& [name, sc] : per_scene) {
    RowSummaries ego, agents;
    sc.Summaries(&ego, &agents);
    for (const auto* group : {&ego, &agents}) {
      const std::string label = name + (group == &ego ? " ego" : " agents") + " (" +
                                std::to_string((*group)[kNoMap].count) + ")";
      std::printf("  %-28s", label.c_str());
      for (int r = 0; r < kNumRows; ++r)
        if (present[r])
          std::printf("      %6.3f / %6.3f", (*group)[r].min_fde, (*group)[r].miss_rate);
      std::printf("\n");
    }
  }
}

// Which rows this drive can give, and why the others are left out.
struct RowPlan {
  bool present[kNumRows] = {};
  std::map<std::string, std::string> omitted;  // row -> reason
};

RowPlan PlanRows(const drive::NuScenesDrive& drv,
                 const std::vector<const drive::SceneInfo*>& scenes, bool recorded_maps,
                 bool no_online) {
  RowPlan plan;
  std::fill(std::begin(plan.present), std::end(plan.present), true);
  std::string no_cameras, no_expansion;
  int without_cameras = 0;
  for (const drive::SceneInfo* s : scenes) {
    if (!recorded_maps && s->camera_frames.empty() && ++without_cameras == 1)
      no_cameras = "no camera images in scene " + s->name;
    const std::string path = drv.MapExpansionPath(s->location);
    if (!std::filesystem::exists(path) && no_expansion.empty())
      no_expansion = "no map expansion in this drive (" + path + " is missing)";
  }
  if (without_cameras == static_cast<int>(scenes.size()))
    no_cameras = "no camera images in this drive";
  if (no_online) no_cameras = "not asked for (--no-online)";
  if (!no_cameras.empty()) {
    for (int r : {kOnlineNoUnc, kOnlineUnc}) {
      plan.present[r] = false;
      plan.omitted[kRows[r]] = no_cameras;
    }
  }
  if (!no_expansion.empty()) {
    for (int r : {kGtMap, kPerturbedNoUnc, kPerturbedOracleUnc}) {
      plan.present[r] = false;
      plan.omitted[kRows[r]] = no_expansion;
    }
  }
  return plan;
}

// Misses of row `from` that row `to` avoids, and the ones it adds.
struct MissFlips {
  int from, to;
  int64_t fixed[2] = {}, broken[2] = {};  // [ego, agents]
  void Count(const AgentPrediction& a, const AgentPrediction& b,
             const std::vector<Eigen::Vector2d>& truth, bool is_ego) {
    const auto sa = metrics::ScoreTrajectory(a.modes, truth);
    const auto sb = metrics::ScoreTrajectory(b.modes, truth);
    if (!sa || !sb) return;
    fixed[is_ego ? 0 : 1] += sa->miss && !sb->miss;
    broken[is_ego ? 0 : 1] += !sa->miss && sb->miss;
  }
};

void AddCounts(const prediction::PerturbationCounts& pc, prediction::PerturbationCounts* total) {
  total->elements += pc.elements;
  total->dropped += pc.dropped;
  total->false_lines += pc.false_lines;
  total->cut += pc.cut;
}

int RunUncertainty(int argc, char** argv) {
  Args args(argc, argv,
            {"drive", "version", "json", "config", "mapper-config", "perturbation-config", "scene",
             "maps", "samples"},
            {"no-online"});
  if (args.Help()) {
    std::printf("%s", kHelp);
    return 0;
  }
  const std::string root = args.Required("drive");
  const std::string version =
      args.Has("version") ? args.Get("version") : drive::FindTableVersion(root);
  // The outputs are opened first: a path that cannot be written stops the run before its
  // minutes of work, not after.
  std::ofstream json_out, samples;
  for (auto [option, out] : {std::pair{"json", &json_out}, std::pair{"samples", &samples}}) {
    if (!args.Has(option)) continue;
    out->open(args.Get(option));
    if (!*out) throw ArgError(std::string("cannot write --") + option + " " + args.Get(option));
  }

  const std::string predictor_config =
      args.Get("config", ResolveRepoFile("configs/predictor.yaml"));
  ConfigReader pcfg = ConfigReader::FromFile(predictor_config);
  ConfigReader psec = pcfg.Child("predictor");
  const prediction::PredictorOptions shipped = prediction::ParsePredictorOptions(psec);
  psec.Finish();
  // Each row's options: the shipped predictor, only the ablation switch set per row.
  prediction::PredictorOptions with = shipped, without = shipped;
  with.use_map_uncertainty = true;
  without.use_map_uncertainty = false;
  // The service's engine options (stamp checks) as shipped; the ego is the headline.
  ConfigReader ssec = pcfg.Child("service");
  prediction::EngineOptions engine_options = prediction::ParseEngineOptions(ssec);
  engine_options.predict_ego = true;

  ConfigReader xcfg = ConfigReader::FromFile(
      args.Get("perturbation-config", ResolveRepoFile("configs/map_perturbation.yaml")));
  ConfigReader xsec = xcfg.Child("perturbation");
  const prediction::MapPerturbationOptions perturbation =
      prediction::ParseMapPerturbationOptions(xsec);
  xsec.Finish();

  const drive::NuScenesDrive drv = drive::NuScenesDrive::Load(root, version);
  const std::vector<const drive::SceneInfo*> scenes = drv.SelectScenes(args.All("scene"));
  const RowPlan plan = PlanRows(drv, scenes, args.Has("maps"), args.Has("no-online"));
  const bool(&present)[kNumRows] = plan.present;
  for (const auto& [row, why] : plan.omitted)
    std::printf("row %s left out: %s\n", row.c_str(), why.c_str());
  const bool want_online = present[kOnlineUnc], want_truth = present[kGtMap];

  std::unique_ptr<mapping::MapperInterface> mapper;
  double tilt_window_s = 0.0;
  if (want_online && !args.Has("maps")) {
    ConfigReader mcfg =
        ConfigReader::FromFile(args.Get("mapper-config", ResolveRepoFile("configs/mapper.yaml")));
    ConfigReader msec = mcfg.Child("mapper");
    const mapping::MapperOptions mopts = mapping::ParseMapperOptions(msec);
    msec.Finish();
    mapper = mapping::CreateMapper(mopts);
    tilt_window_s = mopts.bev.pose_tilt_window_s;
  }
  std::map<int64_t, eval_inputs::RecordedMap> recorded;
  if (args.Has("maps")) {
    BagReader bag(eval_inputs::ResolveBagPath(args.Get("maps")));
    dds::ReadCounts counts;
    for (auto& r : eval_inputs::ReadRecordedMaps(bag, &counts)) {
      const int64_t stamp = r.map.stamp_ns;
      recorded[stamp] = std::move(r);
    }
    std::printf("%zu recorded maps from %s\n", recorded.size(), args.Get("maps").c_str());
  }
  std::map<std::string, std::unique_ptr<drive::MapExpansion>> expansions;

  // Pooled over the drive and per scene: one scene can be far from the pool (a parked ego
  // scores 0 m).
  RowScorers pooled;
  std::vector<std::pair<std::string, RowScorers>> per_scene;
  // What the online maps hold, and which misses the uncertainty turns into hits.
  int64_t map_elements[kNumMapClasses] = {}, derived_lanes = 0, maps_seen = 0;
  double map_b_sum[kNumMapClasses] = {};
  std::vector<MissFlips> flips;
  if (present[kOnlineUnc]) flips.push_back({kOnlineNoUnc, kOnlineUnc});
  if (present[kPerturbedOracleUnc]) flips.push_back({kPerturbedNoUnc, kPerturbedOracleUnc});
  MissFlips* perturbed_flips = present[kPerturbedOracleUnc] ? &flips.back() : nullptr;
  prediction::PerturbationCounts perturbed_total;
  int64_t ticks_total = 0, maps_made = 0, maps_missing = 0, unreadable = 0, gt_failed = 0;
  const auto t_all = std::chrono::steady_clock::now();
  double map_s = 0.0, predict_s = 0.0;
  const int H = shipped.history_steps, F = shipped.future_steps;
  int scene_index = -1;

  for (const drive::SceneInfo* scene_ptr : scenes) {
    const drive::SceneInfo& scene = *scene_ptr;
    ++scene_index;
    per_scene.emplace_back();
    per_scene.back().first = scene.name;
    RowScorers& this_scene = per_scene.back().second;
    drive::MapExpansion* exp = nullptr;
    if (want_truth) {
      auto& e = expansions[scene.location];
      if (!e)
        e = std::make_unique<drive::MapExpansion>(
            drive::MapExpansion::Load(drv.MapExpansionPath(scene.location)));
      exp = e.get();
    }
    const drive::TrackResampler rs(scene);
    const std::vector<int64_t>& ticks = rs.TickStamps();
    const int n = static_cast<int>(ticks.size());
    // Map every tick once (streaming memory runs in order); both online rows reuse these maps.
    if (mapper) mapper->Reset();
    std::vector<VectorMap> online(n);
    std::vector<char> online_ok(n, 0);
    std::vector<TrackedObjects> tracks(n);
    std::vector<EgoState> ego(n);
    const auto t_map = std::chrono::steady_clock::now();
    for (int i = 0; i < n; ++i) {
      if (want_online) {
        if (args.Has("maps")) {
          auto it = recorded.upper_bound(ticks[i]);
          online_ok[i] =
              it != recorded.begin() && (--it)->second.valid && ticks[i] - it->first <= 100'000'000;
          if (online_ok[i]) online[i] = it->second.map;
        } else {
          online_ok[i] =
              MapTick(scene, rs, ticks[i], tilt_window_s, mapper.get(), &online[i], &unreadable);
        }
        online_ok[i] ? ++maps_made : ++maps_missing;
      }
      tracks[i] = rs.TracksAt(ticks[i]);
      tracks[i].stamp_ns = ticks[i];
      ego[i] = rs.EgoAt(ticks[i]);
      ego[i].stamp_ns = ticks[i];
    }
    map_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t_map).count();

    const auto t_pred = std::chrono::steady_clock::now();
    // One engine per row, exactly as the service runs it; only its map input differs
    // (and, for the rows without uncertainty, the ablation switch).
    std::vector<prediction::PredictionEngine> engines;
    for (int r = 0; r < kNumEngineRows; ++r) {
      const bool unc = r == kPerturbedOracleUnc || r == kOnlineUnc || r == kGtMap;
      engines.emplace_back(unc ? with : without, engine_options);
    }
    // The perturbation's further draws (the rows' own engines take draw 0): an engine pair
    // each, [2 d] without b and [2 d + 1] with the oracle's, pooled into the perturbed rows.
    const int extra_draws = present[kPerturbedNoUnc] ? perturbation.draws - 1 : 0;
    std::vector<prediction::PredictionEngine> draw_engines;
    for (int d = 0; d < extra_draws; ++d) {
      draw_engines.emplace_back(without, engine_options);
      draw_engines.emplace_back(with, engine_options);
    }
    // Per tick: which ids exist, for the full-history / full-future test.
    std::vector<std::unordered_map<uint32_t, Eigen::Vector2d>> where(n);
    for (int i = 0; i < n; ++i) {
      for (const auto& a : tracks[i].agents) where[i][a.id] = {a.x_m, a.y_m};
      where[i][prediction::kEgoTrackId] = {ego[i].pose.translation.x(),
                                           ego[i].pose.translation.y()};
    }
    for (int i = 0; i < n; ++i) {
      ++ticks_total;
      const bool scored_tick = i >= H - 1 && i + F < n;
      // Eligible: present at every history tick and every future tick.
      std::unordered_set<uint32_t> eligible;
      std::unordered_map<uint32_t, std::vector<Eigen::Vector2d>> truth_of;
      if (scored_tick) {
        for (const auto& [id, pos] : where[i]) {
          (void)pos;
          bool full = true;
          for (int k = 1; k < H && full; ++k) full = where[i - k].count(id) > 0;
          std::vector<Eigen::Vector2d> truth;
          for (int k = 1; k <= F && full; ++k) {
            auto it = where[i + k].find(id);
            if (it == where[i + k].end())
              full = false;
            else
              truth.push_back(it->second);
          }
          if (!full) continue;
          eligible.insert(id);
          truth_of[id] = std::move(truth);
        }
      }
      // The maps of this tick: the ground truth around the ego and its perturbed copy.
      VectorMap gt, perturbed;
      bool gt_ok = false;
      if (want_truth) {
        try {
          gt = drive::ExtractGroundTruthMap(*exp, ego[i].pose.Planar(), ticks[i]);
          gt_ok = true;
        } catch (const std::exception& e) {
          ++gt_failed;
        }
        if (gt_ok) {
          prediction::PerturbationCounts pc;
          perturbed =
              prediction::PerturbMap(gt, perturbation, static_cast<uint64_t>(ticks[i]), &pc);
          if (scored_tick) AddCounts(pc, &perturbed_total);
        } else {
          eligible.clear();  // every row on the same samples
        }
      }
      const VectorMap* map_of[kNumEngineRows] = {gt_ok ? &gt : nullptr,
                                                 nullptr,
                                                 gt_ok ? &perturbed : nullptr,
                                                 gt_ok ? &perturbed : nullptr,
                                                 online_ok[i] ? &online[i] : nullptr,
                                                 online_ok[i] ? &online[i] : nullptr};
      std::unordered_map<uint32_t, AgentPrediction> pred_of[kNumRows];
      for (int r = 0; r < kNumEngineRows; ++r) {
        if (!present[r]) continue;
        prediction::PredictionEngine& engine = engines[r];
        engine.OnEgo(ego[i]);
        if (map_of[r]) engine.OnMap(*map_of[r], true);
        prediction::EngineOutput out = engine.OnTracks(tracks[i], &eligible);
        for (auto& a : out.set.agents) pred_of[r][a.agent_id] = std::move(a);
      }
      std::vector<std::unordered_map<uint32_t, AgentPrediction>> draw_pred(draw_engines.size());
      for (int d = 0; d < extra_draws; ++d) {
        VectorMap drawn;
        if (gt_ok) {
          prediction::PerturbationCounts pc;
          drawn = prediction::PerturbMap(
              gt, perturbation, prediction::DrawStream(static_cast<uint64_t>(ticks[i]), d + 1),
              &pc);
          if (scored_tick) AddCounts(pc, &perturbed_total);
        }
        for (int k : {2 * d, 2 * d + 1}) {
          prediction::PredictionEngine& engine = draw_engines[k];
          engine.OnEgo(ego[i]);
          if (gt_ok) engine.OnMap(drawn, true);
          prediction::EngineOutput out = engine.OnTracks(tracks[i], &eligible);
          for (auto& a : out.set.agents) draw_pred[k][a.agent_id] = std::move(a);
        }
      }
      if (online_ok[i] && scored_tick && !eligible.empty()) {
        ++maps_seen;
        const prediction::MapContext* ctx = engines[kOnlineUnc].MapAt(ticks[i]);
        if (ctx) derived_lanes += ctx->counters().derived_centerlines;
        for (const MapElement& e : online[i].elements) {
          const int c = static_cast<int>(e.Label());
          ++map_elements[c];
          double b = 0.0;
          for (const MapVertex& v : e.vertices) b += 0.5 * (v.b_x + v.b_y);
          map_b_sum[c] += e.vertices.empty() ? 0.0 : b / e.vertices.size();
        }
        if (samples.is_open() && gt_ok) {
          // The online map's lines against the ground truth, in the online map's ego axes.
          nlohmann::json verts = nlohmann::json::array();
          const Pose2& me = online[i].ego_pose;
          const double cs = std::cos(me.yaw), sn = std::sin(me.yaw);
          for (const MapElement& e : online[i].elements) {
            const MapClass c = e.Label();
            if (c != MapClass::kDivider && c != MapClass::kBoundary) continue;
            for (const MapVertex& v : e.vertices) {
              const Eigen::Vector2d g(me.x + cs * v.x - sn * v.y, me.y + sn * v.x + cs * v.y);
              Eigen::Vector2d err;
              if (!ErrorToTruth(gt, c, g, &err)) continue;
              verts.push_back({static_cast<int>(c), v.x, v.y, v.b_x, v.b_y,
                               cs * err.x() + sn * err.y(), -sn * err.x() + cs * err.y(), e.score});
            }
          }
          samples << nlohmann::json{{"tick", i}, {"scene", scene_index}, {"verts", verts}}.dump()
                  << "\n";
        }
      }
      for (uint32_t id : eligible) {
        prediction::AgentTrack track;
        if (!engines[kNoMap].TrackAt(id, ticks[i], &track) ||
            static_cast<int>(track.history.size()) < H)
          continue;
        bool all = true;
        for (int r = 0; r < kNumEngineRows; ++r) all &= !present[r] || pred_of[r].count(id) > 0;
        if (!all) continue;
        pred_of[kConstantVelocity][id] = prediction::PredictConstantVelocity(track, shipped);
        const std::vector<Eigen::Vector2d>& truth = truth_of[id];
        const bool is_ego = id == prediction::kEgoTrackId;
        for (int r = 0; r < kNumRows; ++r)
          if (present[r]) {
            pooled.Add(r, pred_of[r][id], truth, is_ego);
            this_scene.Add(r, pred_of[r][id], truth, is_ego);
          }
        for (MissFlips& f : flips) f.Count(pred_of[f.from][id], pred_of[f.to][id], truth, is_ego);
        for (int d = 0; d < extra_draws; ++d) {
          const auto a = draw_pred[2 * d].find(id), b = draw_pred[2 * d + 1].find(id);
          if (a == draw_pred[2 * d].end() || b == draw_pred[2 * d + 1].end()) continue;
          for (RowScorers* sc : {&pooled, &this_scene}) {
            sc->Add(kPerturbedNoUnc, a->second, truth, is_ego);
            sc->Add(kPerturbedOracleUnc, b->second, truth, is_ego);
          }
          perturbed_flips->Count(a->second, b->second, truth, is_ego);
        }
        if (samples.is_open() && track.cls != AgentClass::kPedestrian) {
          const prediction::MotionState ms = prediction::EstimateMotion(track, shipped);
          nlohmann::json j{{"scene", scene_index},
                           {"i", i},
                           {"id", id},
                           {"ego", is_ego},
                           {"v", ms.speed_mps},
                           {"w", ms.yaw_rate_rps},
                           {"a", ms.accel_mps2},
                           {"pose", {ms.pose.x, ms.pose.y, ms.pose.yaw}},
                           {"map", online_ok[i] != 0}};
          j["truth"] = nlohmann::json::array();
          for (int k : {9, 19, 29}) j["truth"].push_back({truth[k].x(), truth[k].y()});
          for (int r = 0; r < kNumRows; ++r) {
            if (!present[r]) continue;
            const auto sc = metrics::ScoreTrajectory(pred_of[r][id].modes, truth);
            nlohmann::json row{{"row", kRows[r]},
                               {"fde", sc ? sc->min_fde : -1.0},
                               {"ade", sc ? sc->min_ade : -1.0},
                               {"miss", sc ? sc->miss : true}};
            row["ends"] = nlohmann::json::array();
            row["p"] = nlohmann::json::array();
            for (const auto& md : pred_of[r][id].modes) {
              row["ends"].push_back({md.steps.back().x, md.steps.back().y});
              row["p"].push_back(md.probability);
            }
            const prediction::MapContext* ctx =
                r < kNumEngineRows ? engines[r].MapAt(ticks[i]) : nullptr;
            if (ctx) {
              // The same predictor on the same map again, for what the modes came from.
              prediction::PredictionDebug dbg;
              (void)engines[r].predictor().Predict(track, *ctx, &dbg);
              row["goals"] = nlohmann::json::array();
              for (const auto& g : dbg.chosen)
                row["goals"].push_back({dbg.kinds[g.path], g.path, g.s, g.score,
                                        dbg.base_scores[g.path], g.log_road, g.off_road});
              int lanes = 0;
              row["lane_priors"] = nlohmann::json::array();
              for (size_t k = 0; k < dbg.kinds.size(); ++k)
                if (dbg.kinds[k] == static_cast<int>(prediction::PathKind::kLane)) {
                  ++lanes;
                  row["lane_priors"].push_back(dbg.base_scores[k]);
                }
              row["lane_paths"] = lanes;
            }
            j["rows"].push_back(row);
          }
          // The map along the true future (every 0.5 s): nearest lane in the direction of
          // travel and nearest boundary, online (with b) and ground truth.
          const prediction::MapContext* on =
              present[kOnlineUnc] ? engines[kOnlineUnc].MapAt(ticks[i]) : nullptr;
          const prediction::MapContext* tr = gt_ok ? engines[kGtMap].MapAt(ticks[i]) : nullptr;
          j["on"] = nlohmann::json::array();
          j["gt"] = nlohmann::json::array();
          Eigen::Vector2d prev(ms.pose.x, ms.pose.y);
          for (int k = 4; k < F; k += 5) {
            const Eigen::Vector2d d = truth[k] - prev;
            const double hd = d.norm() > 0.2 ? std::atan2(d.y(), d.x()) : ms.pose.yaw;
            prev = truth[k];
            if (on) {
              const NearLane lo = NearestLane(*on, truth[k], hd);
              const NearLane bo = NearestBoundary(*on, truth[k]);
              j["on"].push_back({lo.dist, lo.sigma, lo.conf, bo.dist, bo.sigma, bo.conf});
            }
            if (tr)
              j["gt"].push_back(
                  {NearestLane(*tr, truth[k], hd).dist, NearestBoundary(*tr, truth[k]).dist});
          }
          samples << j.dump() << "\n";
        }
      }
    }
    predict_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t_pred).count();
    std::printf("scene %s (%s): %d ticks%s\n", scene.name.c_str(), scene.condition.c_str(), n,
                want_online ? " mapped" : "");
    std::fflush(stdout);
  }

  RowSummaries ego_rows, agent_rows;
  metrics::DisplacementSummary class_rows[kNumAgentClasses][kNumRows];
  pooled.Summaries(&ego_rows, &agent_rows);
  for (int r = 0; r < kNumRows; ++r) {
    const metrics::PredictionReport rep = pooled.agents[r].Report();
    for (int c = 0; c < kNumAgentClasses; ++c) class_rows[c][r] = rep.by_class[c];
  }
  const int ref_row = present[kOnlineNoUnc] ? kOnlineNoUnc : kNoMap;
  const double total_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t_all).count();
  const char* mode_selection = prediction::ModeSelectionName(shipped.mode_selection);
  std::printf(
      "\nmap uncertainty in trajectory prediction (%% change against %s; predictor %s, "
      "modes by %s)\n",
      kRows[ref_row], predictor_config.c_str(), mode_selection);
  PrintTable("ego vehicle (headline, as in the paper)", ego_rows, present, ref_row);
  PrintTable("tracked agents with full 2 s history and 3 s future", agent_rows, present, ref_row);
  for (int c = 0; c < kNumAgentClasses; ++c) {
    if (class_rows[c][kNoMap].count == 0) continue;
    const std::string title = std::string("  of which ") + kAgentClassNames[c];
    PrintTable(title.c_str(), class_rows[c], present, ref_row);
  }
  for (const auto& [row, why] : plan.omitted)
    std::printf("  %-20s left out: %s\n", row.c_str(), why.c_str());
  if (per_scene.size() > 1) PrintPerScene(per_scene, present);
  std::printf(
      "\n%lld ticks, %lld online maps (%lld ticks without a map), %lld unreadable images, "
      "%lld ground-truth extractions failed; mapping %.1f s, prediction %.1f s, total %.1f s\n",
      static_cast<long long>(ticks_total), static_cast<long long>(maps_made),
      static_cast<long long>(maps_missing), static_cast<long long>(unreadable),
      static_cast<long long>(gt_failed), map_s, predict_s, total_s);
  if (want_online) {
    std::printf("online maps: %lld used;", static_cast<long long>(maps_seen));
    for (int c = 0; c < kNumMapClasses; ++c)
      std::printf(" %s %.1f/map (mean b %.2f m)", kMapClassNames[c],
                  maps_seen ? double(map_elements[c]) / maps_seen : 0.0,
                  map_elements[c] ? map_b_sum[c] / map_elements[c] : 0.0);
    std::printf("; derived lane centerlines %.1f/map\n",
                maps_seen ? double(derived_lanes) / maps_seen : 0.0);
  }
  if (want_truth)
    std::printf(
        "perturbed maps (%d draws per tick, pooled: the perturbed rows score %d x the samples "
        "of the others): %lld elements, %lld dropped, %lld false lines, %lld cut short\n",
        perturbation.draws, perturbation.draws, static_cast<long long>(perturbed_total.elements),
        static_cast<long long>(perturbed_total.dropped),
        static_cast<long long>(perturbed_total.false_lines),
        static_cast<long long>(perturbed_total.cut));
  for (const MissFlips& f : flips)
    std::printf("misses of %s that %s avoids / adds: ego %lld / %lld, agents %lld / %lld\n",
                kRows[f.from], kRows[f.to], static_cast<long long>(f.fixed[0]),
                static_cast<long long>(f.broken[0]), static_cast<long long>(f.fixed[1]),
                static_cast<long long>(f.broken[1]));

  if (samples.is_open() && !samples.flush())
    throw std::runtime_error("failed writing --samples " + args.Get("samples"));
  if (args.Has("json")) {
    nlohmann::json j;
    j["headline"] = "ego";
    j["rows"] = RowsJson(ego_rows, present);
    j["agents"] = RowsJson(agent_rows, present);
    for (int c = 0; c < kNumAgentClasses; ++c)
      if (class_rows[c][kNoMap].count > 0)
        j["agents_by_class"][kAgentClassNames[c]] = RowsJson(class_rows[c], present);
    j["by_scene"] = nlohmann::json::object();
    for (const auto& [name, sc] : per_scene) {
      RowSummaries ego, agents;
      sc.Summaries(&ego, &agents);
      j["by_scene"][name] = {{"rows", RowsJson(ego, present)},
                             {"agents", RowsJson(agents, present)}};
    }
    j["omitted"] = nlohmann::json::object();
    for (const auto& [row, why] : plan.omitted) j["omitted"][row] = why;
    j["counts"] = {{"ticks", ticks_total},
                   {"online_maps", maps_made},
                   {"ticks_without_map", maps_missing},
                   {"ego_samples", ego_rows[kNoMap].count},
                   {"agent_samples", agent_rows[kNoMap].count},
                   {"unreadable_images", unreadable},
                   {"ground_truth_failed", gt_failed}};
    if (want_truth)
      j["perturbation"] = {{"seed", perturbation.seed},
                           {"draws", perturbation.draws},
                           {"elements", perturbed_total.elements},
                           {"dropped", perturbed_total.dropped},
                           {"false_lines", perturbed_total.false_lines},
                           {"cut", perturbed_total.cut}};
    j["drive"] = root;
    j["predictor"] = {{"config", predictor_config}, {"mode_selection", mode_selection}};
    json_out << j.dump(2) << "\n";
    if (!json_out.flush()) throw std::runtime_error("failed writing --json " + args.Get("json"));
  }
  return ego_rows[kNoMap].count > 0 ? 0 : 1;
}

int RunExperiment(int argc, char** argv) {
  if (argc < 2 || std::string(argv[1]) == "--help" || std::string(argv[1]) == "-h") {
    std::printf("usage: mapunc experiment uncertainty --drive DIR [...]  (see --help of it)\n\n%s",
                kHelp);
    return argc < 2 ? 1 : 0;
  }
  const std::string what = argv[1];
  if (what == "uncertainty") return RunUncertainty(argc - 1, argv + 1);
  std::fprintf(stderr, "mapunc experiment: unknown experiment '%s' (uncertainty)\n", what.c_str());
  return 1;
}

RegisterCommand reg("experiment", "offline experiments: does the map uncertainty help prediction",
                    RunExperiment);

}  // namespace
}  // namespace mapunc::tools
