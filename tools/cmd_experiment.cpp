// `mapunc experiment uncertainty`: does the map's uncertainty help prediction?
// Runs the mapper core and the predictor core offline (no DDS) on a drive and
// scores four rows on the same agents at the same times:
//   gt_map           the ground-truth map (b = 0)
//   online_no_unc    the online maps with b treated as zero (use_map_uncertainty: false)
//   online_unc       the same online maps with their b
//   constant_velocity
// The drive is mapped once; both online rows read the very same maps, and the
// predictor differs only in the ablation switch.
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
#include <vector>

#include "common/args.hpp"
#include "common/config_reader.hpp"
#include "common/log.hpp"
#include "drive/ground_truth_map.hpp"
#include "drive/map_expansion.hpp"
#include "drive/nuscenes_drive.hpp"
#include "drive/track_resampler.hpp"
#include "mapping/mapper_interface.hpp"
#include "mapping/mapper_options.hpp"
#include "metrics/prediction_metrics.hpp"
#include "prediction/agent_history.hpp"
#include "prediction/ego_agent.hpp"
#include "prediction/goal_predictor.hpp"
#include "prediction/map_context.hpp"
#include "prediction/motion_state.hpp"
#include "prediction/predictor_options.hpp"
#include "tools/command_registry.hpp"
#include "tools/drive_camera_set.hpp"
#include "tools/eval_inputs.hpp"

namespace mapunc::tools {
namespace {

constexpr const char* kHelp =
    "usage: mapunc experiment uncertainty --drive DIR [--version V] [--json OUT]\n"
    "                                     [--config FILE] [--mapper-config FILE] [--scene NAME]\n"
    "\n"
    "Maps every 10 Hz tick of the drive with the mapper core, then predicts (no DDS) the ego\n"
    "and every agent with a full 2 s history and 3 s future, four ways: on the ground-truth\n"
    "map (b = 0), on the online map without uncertainty (b treated as zero, nothing else\n"
    "changed), on the same online map with uncertainty, and by constant velocity. Prints\n"
    "minADE / minFDE / MR (best mode by final displacement, miss > 2 m) with the change\n"
    "against the row without uncertainty, for the ego (the headline, as in the paper) and\n"
    "for the tracked agents.\n"
    "\n"
    "  --drive DIR          dataroot (nuScenes layout)\n"
    "  --version V          table directory (default: the single v1.0-* under DIR)\n"
    "  --json OUT           rows.<row>.{minADE,minFDE,MR,count} (ego, the headline),\n"
    "                       agents.<row>.* (tracked agents), plus counts\n"
    "  --config FILE        predictor configuration (default configs/predictor.yaml)\n"
    "  --mapper-config FILE mapper configuration (default configs/mapper.yaml)\n"
    "  --scene NAME         only this scene (repeatable)\n"
    "  --maps FILE          use maps recorded by `mapunc map` instead of mapping here (the\n"
    "                       newest map at or before each tick, within 100 ms): for quick\n"
    "                       iterations; the reported figures come from the default path\n"
    "  --samples FILE       diagnostics: one JSON line per scored vehicle sample (errors of\n"
    "                       every row, the map near its true future) and per tick the online\n"
    "                       map's divider/boundary vertices with b and their error to the\n"
    "                       ground truth\n";

const char* const kRows[] = {"gt_map", "online_no_unc", "online_unc", "constant_velocity"};
constexpr int kNumRows = 4;

// The online map at one tick, or none when no camera could be used.
bool MapTick(const drive::SceneInfo& scene, int64_t t, mapping::MapperInterface* mapper,
             VectorMap* map, int64_t* unreadable) {
  const mapping::CameraSet set =
      tools::CameraSetAt(scene, t, [unreadable](const std::string&) { ++*unreadable; });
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

void PrintTable(const char* title, const metrics::DisplacementSummary (&rows)[kNumRows]) {
  const auto& ref = rows[1];
  std::printf("\n%s (count %lld)\n", title, static_cast<long long>(rows[0].count));
  std::printf("  %-20s %9s %8s %9s %8s %7s %8s\n", "row", "minADE", "(%)", "minFDE", "(%)", "MR",
              "(%)");
  for (int r = 0; r < kNumRows; ++r) {
    const auto& s = rows[r];
    std::printf("  %-20s %9.4f %+7.1f%% %9.4f %+7.1f%% %7.4f %+7.1f%%\n", kRows[r], s.min_ade,
                Change(s.min_ade, ref.min_ade), s.min_fde, Change(s.min_fde, ref.min_fde),
                s.miss_rate, Change(s.miss_rate, ref.miss_rate));
  }
}

nlohmann::json RowsJson(const metrics::DisplacementSummary (&rows)[kNumRows]) {
  nlohmann::json j;
  for (int r = 0; r < kNumRows; ++r) {
    j[kRows[r]]["minADE"] = rows[r].min_ade;
    j[kRows[r]]["minFDE"] = rows[r].min_fde;
    j[kRows[r]]["MR"] = rows[r].miss_rate;
    j[kRows[r]]["count"] = rows[r].count;
  }
  return j;
}

int RunUncertainty(int argc, char** argv) {
  Args args(argc, argv,
            {"drive", "version", "json", "config", "mapper-config", "scene", "maps", "samples"},
            {});
  if (args.Help()) {
    std::printf("%s", kHelp);
    return 0;
  }
  const std::string root = args.Required("drive");
  const std::string version =
      args.Has("version") ? args.Get("version") : drive::FindTableVersion(root);
  const std::vector<std::string> only = args.All("scene");

  ConfigReader pcfg = ConfigReader::FromFile(args.Get("config", "configs/predictor.yaml"));
  ConfigReader psec = pcfg.Child("predictor");
  prediction::PredictorOptions with = prediction::ParsePredictorOptions(psec);
  psec.Finish();
  with.use_map_uncertainty = true;
  prediction::PredictorOptions without = with;
  without.use_map_uncertainty = false;  // the only difference between the two online rows

  ConfigReader mcfg = ConfigReader::FromFile(args.Get("mapper-config", "configs/mapper.yaml"));
  ConfigReader msec = mcfg.Child("mapper");
  const mapping::MapperOptions mopts = mapping::ParseMapperOptions(msec);
  msec.Finish();
  auto mapper = mapping::CreateMapper(mopts);

  const drive::NuScenesDrive drv = drive::NuScenesDrive::Load(root, version);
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
  const prediction::GoalPredictor pred_with(with), pred_without(without);

  metrics::PredictionScorer ego_scorers[kNumRows], agent_scorers[kNumRows];
  // What the online maps hold, and which misses the uncertainty turns into hits.
  int64_t map_elements[kNumMapClasses] = {}, derived_lanes = 0, maps_seen = 0;
  double map_b_sum[kNumMapClasses] = {};
  int64_t fixed[2] = {}, broken[2] = {};  // [ego, agents]
  int64_t ticks_total = 0, maps_made = 0, maps_missing = 0, unreadable = 0, gt_failed = 0;
  const auto t_all = std::chrono::steady_clock::now();
  double map_s = 0.0, predict_s = 0.0;
  const int H = with.history_steps, F = with.future_steps;
  std::ofstream samples;
  if (args.Has("samples")) samples.open(args.Get("samples"));
  int scene_index = -1;

  for (const drive::SceneInfo& scene : drv.scenes()) {
    if (!only.empty() && std::find(only.begin(), only.end(), scene.name) == only.end()) continue;
    ++scene_index;
    auto& exp = expansions[scene.location];
    if (!exp)
      exp = std::make_unique<drive::MapExpansion>(
          drive::MapExpansion::Load(drv.MapExpansionPath(scene.location)));
    const drive::TrackResampler rs(scene);
    const std::vector<int64_t>& ticks = rs.TickStamps();
    const int n = static_cast<int>(ticks.size());
    // Map every tick once (streaming memory runs in order); both online rows reuse these maps.
    mapper->Reset();
    std::vector<VectorMap> online(n);
    std::vector<char> online_ok(n, 0);
    std::vector<TrackedObjects> tracks(n);
    std::vector<EgoState> ego(n);
    const auto t_map = std::chrono::steady_clock::now();
    for (int i = 0; i < n; ++i) {
      if (args.Has("maps")) {
        auto it = recorded.upper_bound(ticks[i]);
        online_ok[i] =
            it != recorded.begin() && (--it)->second.valid && ticks[i] - it->first <= 100'000'000;
        if (online_ok[i]) online[i] = it->second.map;
      } else {
        online_ok[i] = MapTick(scene, ticks[i], mapper.get(), &online[i], &unreadable);
      }
      online_ok[i] ? ++maps_made : ++maps_missing;
      tracks[i] = rs.TracksAt(ticks[i]);
      ego[i] = rs.EgoAt(ticks[i]);
    }
    map_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t_map).count();

    const auto t_pred = std::chrono::steady_clock::now();
    prediction::AgentHistoryBuffer history(H, with.step_s);
    // Per tick: which ids exist, for the full-history / full-future test.
    std::vector<std::unordered_map<uint32_t, Eigen::Vector2d>> where(n);
    for (int i = 0; i < n; ++i) {
      for (const auto& a : tracks[i].agents) where[i][a.id] = {a.x_m, a.y_m};
      where[i][prediction::kEgoTrackId] = {ego[i].pose.translation.x(),
                                           ego[i].pose.translation.y()};
    }
    for (int i = 0; i < n; ++i) {
      TrackedObjects in = tracks[i];
      in.stamp_ns = ticks[i];
      in.agents.push_back(prediction::EgoAsAgent(ego[i]));
      history.Update(in);
      ++ticks_total;
      if (i < H - 1 || i + F >= n) continue;
      // The ground-truth map around the ego now, and the two views of the online map.
      VectorMap gt;
      try {
        gt = drive::ExtractGroundTruthMap(*exp, ego[i].pose.Planar(), ticks[i]);
      } catch (const std::exception& e) {
        ++gt_failed;
        continue;
      }
      const prediction::MapContext ctx_gt = prediction::MapContext::Build(gt, with);
      prediction::MapContext ctx_with, ctx_without;
      if (online_ok[i]) {
        ctx_with = prediction::MapContext::Build(online[i], with);
        ctx_without = prediction::MapContext::Build(online[i], without);
        ++maps_seen;
        if (samples.is_open()) {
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
        derived_lanes += ctx_with.counters().derived_centerlines;
        for (const MapElement& e : online[i].elements) {
          const int c = static_cast<int>(e.Label());
          ++map_elements[c];
          double b = 0.0;
          for (const MapVertex& v : e.vertices) b += 0.5 * (v.b_x + v.b_y);
          map_b_sum[c] += e.vertices.empty() ? 0.0 : b / e.vertices.size();
        }
      }
      for (const auto& [id, pos] : where[i]) {
        (void)pos;
        // Eligible: present at every history tick and every future tick.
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
        prediction::AgentTrack track;
        if (!history.TrackAt(id, ticks[i], &track) || static_cast<int>(track.history.size()) < H)
          continue;
        const bool is_ego = id == prediction::kEgoTrackId;
        prediction::PredictionDebug dbg[3];
        prediction::PredictionDebug* want = samples.is_open() ? dbg : nullptr;
        const AgentPrediction p[kNumRows] = {
            pred_with.Predict(track, ctx_gt, want ? &dbg[0] : nullptr),
            pred_without.Predict(track, ctx_without, want ? &dbg[1] : nullptr),
            pred_with.Predict(track, ctx_with, want ? &dbg[2] : nullptr),
            prediction::PredictConstantVelocity(track, with)};
        for (int r = 0; r < kNumRows; ++r)
          (void)(is_ego ? ego_scorers[r] : agent_scorers[r]).Add(p[r], truth, is_ego);
        const auto s_without = metrics::ScoreTrajectory(p[1].modes, truth);
        const auto s_with = metrics::ScoreTrajectory(p[2].modes, truth);
        if (samples.is_open() && track.cls != AgentClass::kPedestrian) {
          const prediction::MotionState ms = prediction::EstimateMotion(track, with);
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
            const auto sc = metrics::ScoreTrajectory(p[r].modes, truth);
            nlohmann::json row{{"fde", sc ? sc->min_fde : -1.0},
                               {"ade", sc ? sc->min_ade : -1.0},
                               {"miss", sc ? sc->miss : true}};
            row["ends"] = nlohmann::json::array();
            row["p"] = nlohmann::json::array();
            for (const auto& md : p[r].modes) {
              row["ends"].push_back({md.steps.back().x, md.steps.back().y});
              row["p"].push_back(md.probability);
            }
            if (r < 3) {
              row["goals"] = nlohmann::json::array();
              for (const auto& g : dbg[r].chosen)
                row["goals"].push_back({dbg[r].kinds[g.path], g.path, g.s, g.score,
                                        dbg[r].base_scores[g.path], g.log_road, g.off_road});
              int lanes = 0;
              for (int kd : dbg[r].kinds) lanes += kd == 0;
              row["lane_paths"] = lanes;
            }
            j["rows"].push_back(row);
          }
          // The map along the true future (every 0.5 s): nearest lane in the direction of
          // travel and nearest boundary, online (with b) and ground truth.
          j["on"] = nlohmann::json::array();
          j["gt"] = nlohmann::json::array();
          Eigen::Vector2d prev(ms.pose.x, ms.pose.y);
          for (int k = 4; k < F; k += 5) {
            const Eigen::Vector2d d = truth[k] - prev;
            const double hd = d.norm() > 0.2 ? std::atan2(d.y(), d.x()) : ms.pose.yaw;
            prev = truth[k];
            const NearLane lo = NearestLane(ctx_with, truth[k], hd);
            const NearLane bo = NearestBoundary(ctx_with, truth[k]);
            const NearLane lg = NearestLane(ctx_gt, truth[k], hd);
            const NearLane bg = NearestBoundary(ctx_gt, truth[k]);
            j["on"].push_back({lo.dist, lo.sigma, lo.conf, bo.dist, bo.sigma, bo.conf});
            j["gt"].push_back({lg.dist, bg.dist});
          }
          samples << j.dump() << "\n";
        }
        if (s_without && s_with) {
          fixed[is_ego ? 0 : 1] += s_without->miss && !s_with->miss;
          broken[is_ego ? 0 : 1] += !s_without->miss && s_with->miss;
        }
      }
    }
    predict_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t_pred).count();
    std::printf("scene %s (%s): %d ticks mapped\n", scene.name.c_str(), scene.condition.c_str(), n);
    std::fflush(stdout);
  }

  metrics::DisplacementSummary ego_rows[kNumRows], agent_rows[kNumRows];
  metrics::DisplacementSummary class_rows[kNumAgentClasses][kNumRows];
  for (int r = 0; r < kNumRows; ++r) {
    ego_rows[r] = ego_scorers[r].Report().ego;
    const metrics::PredictionReport rep = agent_scorers[r].Report();
    agent_rows[r] = rep.overall;
    for (int c = 0; c < kNumAgentClasses; ++c) class_rows[c][r] = rep.by_class[c];
  }
  const double total_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t_all).count();
  std::printf("\nmap uncertainty in trajectory prediction (%% change against online_no_unc)\n");
  PrintTable("ego vehicle (headline, as in the paper)", ego_rows);
  PrintTable("tracked agents with full 2 s history and 3 s future", agent_rows);
  for (int c = 0; c < kNumAgentClasses; ++c) {
    if (class_rows[c][0].count == 0) continue;
    const std::string title = std::string("  of which ") + kAgentClassNames[c];
    PrintTable(title.c_str(), class_rows[c]);
  }
  std::printf(
      "\n%lld ticks, %lld online maps (%lld ticks without a map), %lld unreadable images, "
      "%lld ground-truth extractions failed; mapping %.1f s, prediction %.1f s, total %.1f s\n",
      static_cast<long long>(ticks_total), static_cast<long long>(maps_made),
      static_cast<long long>(maps_missing), static_cast<long long>(unreadable),
      static_cast<long long>(gt_failed), map_s, predict_s, total_s);

  std::printf("online maps: %lld used;", static_cast<long long>(maps_seen));
  for (int c = 0; c < kNumMapClasses; ++c)
    std::printf(" %s %.1f/map (mean b %.2f m)", kMapClassNames[c],
                maps_seen ? double(map_elements[c]) / maps_seen : 0.0,
                map_elements[c] ? map_b_sum[c] / map_elements[c] : 0.0);
  std::printf("; derived lane centerlines %.1f/map\n",
              maps_seen ? double(derived_lanes) / maps_seen : 0.0);
  std::printf(
      "misses of online_no_unc that online_unc avoids / misses online_unc adds: ego %lld / %lld, "
      "agents %lld / %lld\n",
      static_cast<long long>(fixed[0]), static_cast<long long>(broken[0]),
      static_cast<long long>(fixed[1]), static_cast<long long>(broken[1]));

  if (args.Has("json")) {
    nlohmann::json j;
    j["headline"] = "ego";
    j["rows"] = RowsJson(ego_rows);
    j["agents"] = RowsJson(agent_rows);
    for (int c = 0; c < kNumAgentClasses; ++c)
      if (class_rows[c][0].count > 0)
        j["agents_by_class"][kAgentClassNames[c]] = RowsJson(class_rows[c]);
    j["counts"] = {{"ticks", ticks_total},
                   {"online_maps", maps_made},
                   {"ticks_without_map", maps_missing},
                   {"ego_samples", ego_rows[0].count},
                   {"agent_samples", agent_rows[0].count},
                   {"unreadable_images", unreadable}};
    j["drive"] = root;
    std::ofstream f(args.Get("json"));
    f << j.dump(2) << "\n";
    if (!f) {
      std::fprintf(stderr, "cannot write %s\n", args.Get("json").c_str());
      return 1;
    }
  }
  return ego_rows[0].count > 0 ? 0 : 1;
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
