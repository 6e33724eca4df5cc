#include "run/run_figures.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <memory>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <unordered_map>
#include <unordered_set>

#include "drive/ground_truth_map.hpp"
#include "drive/map_expansion.hpp"
#include "drive/nuscenes_drive.hpp"
#include "drive/track_resampler.hpp"
#include "viz/bev_canvas.hpp"
#include "viz/figure_frame.hpp"
#include "viz/map_drawing.hpp"
#include "viz/map_panel.hpp"

namespace mapunc::run {
namespace {

namespace fs = std::filesystem;

constexpr int64_t kStepNs = 100'000'000;

// The drive as the figures need it: scene by time, ground truth, true futures.
class DriveTruth {
 public:
  DriveTruth(const std::string& dataroot, const std::string& version)
      : drive_(drive::NuScenesDrive::Load(dataroot, version)) {
    for (const auto& s : drive_.scenes())
      resamplers_.push_back(std::make_unique<drive::TrackResampler>(s));
  }
  int SceneAt(int64_t t) const {
    for (size_t i = 0; i < drive_.scenes().size(); ++i)
      if (t >= drive_.scenes()[i].start_ns() && t <= drive_.scenes()[i].end_ns())
        return static_cast<int>(i);
    return -1;
  }
  std::vector<MapElement> GroundTruth(int scene, const Pose2& ego) {
    const std::string& loc = drive_.scenes()[scene].location;
    auto it = expansions_.find(loc);
    if (it == expansions_.end())
      it = expansions_
               .emplace(loc, std::make_unique<drive::MapExpansion>(
                                 drive::MapExpansion::Load(drive_.MapExpansionPath(loc))))
               .first;
    return drive::ExtractGroundTruth(*it->second, ego);
  }
  // Global positions of an agent (or the ego) at t0 + k step, k = 1..n, while it exists.
  std::vector<Eigen::Vector2d> Future(int scene, uint32_t id, bool ego, int64_t t0, int n) const {
    std::vector<Eigen::Vector2d> out;
    const auto& r = *resamplers_[scene];
    const int64_t end = drive_.scenes()[scene].end_ns();
    for (int k = 1; k <= n && t0 + k * kStepNs <= end; ++k) {
      const int64_t t = t0 + k * kStepNs;
      if (ego) {
        const EgoState e = r.EgoAt(t);
        out.emplace_back(e.pose.translation.x(), e.pose.translation.y());
        continue;
      }
      bool found = false;
      for (const auto& a : r.TracksAt(t).agents)
        if (a.id == id) {
          out.emplace_back(a.x_m, a.y_m);
          found = true;
          break;
        }
      if (!found) break;
    }
    return out;
  }
  TrackedObjects TracksAt(int scene, int64_t t) const { return resamplers_[scene]->TracksAt(t); }

 private:
  drive::NuScenesDrive drive_;
  std::vector<std::unique_ptr<drive::TrackResampler>> resamplers_;
  std::map<std::string, std::unique_ptr<drive::MapExpansion>> expansions_;
};

bool IsEgo(uint32_t id) { return id == 0xFFFFFFFFu; }

const PredictionSet* PredictionFor(const std::vector<PredictionSet>& sets, int64_t map_stamp) {
  const PredictionSet* best = nullptr;
  for (const auto& p : sets)
    if (p.map_stamp_ns == map_stamp && (!best || p.stamp_ns < best->stamp_ns)) best = &p;
  return best;
}

// End point of the most probable mode.
std::optional<Eigen::Vector2d> TopEnd(const AgentPrediction& a) {
  const TrajectoryMode* best = nullptr;
  for (const auto& m : a.modes)
    if (!m.steps.empty() && (!best || m.probability > best->probability)) best = &m;
  if (!best) return std::nullopt;
  return Eigen::Vector2d(best->steps.back().x, best->steps.back().y);
}

const cv::Scalar kAgentColour{90, 90, 200};
const cv::Scalar kTrueFutureColour{30, 30, 30};

void DrawAgents(viz::BevCanvas& c, const TrackedObjects& tracks, const Pose2& ego) {
  const Pose2 inv = ego.Inverse();
  for (const auto& a : tracks.agents) {
    const Pose2 p = inv.Compose({a.x_m, a.y_m, a.yaw_rad});
    viz::DrawAgentBox(c, p, std::max(a.length_m, 0.5), std::max(a.width_m, 0.5), kAgentColour);
  }
}

// Predicted modes against the true future over the online map. The ego's modes (or, with
// `only`, those agents') are drawn with each mode's probability and the per-step 1-sigma
// ellipses of the predicted Laplace scale; the other agents' modes plainly.
cv::Mat PredictionPanel(DriveTruth& truth, int scene, const VectorMap& map,
                        const PredictionSet& set, const std::string& title,
                        const std::vector<uint32_t>& only = {}) {
  viz::BevCanvas c;
  viz::MapStyle style;
  style.draw_ellipses = false;
  style.draw_vertices = false;
  style.line_width_px = 1.5;
  viz::DrawGrid(c);
  viz::DrawMap(c, map.elements, style);
  DrawAgents(c, truth.TracksAt(scene, set.stamp_ns), map.ego_pose);
  viz::DrawEgo(c);
  for (const auto& a : set.agents) {
    const bool focus = only.empty() ? IsEgo(a.agent_id)
                                    : std::find(only.begin(), only.end(), a.agent_id) != only.end();
    if (!only.empty() && !focus) continue;
    const auto future = truth.Future(scene, a.agent_id, IsEgo(a.agent_id), set.stamp_ns, 30);
    if (!future.empty()) viz::DrawTrueFuture(c, future, map.ego_pose, kTrueFutureColour);
    viz::TrajectoryStyle ts;
    ts.draw_step_scale = focus;
    ts.label_probabilities = focus;
    viz::DrawPrediction(c, a, map.ego_pose, ts);
  }
  viz::DrawScaleBar(c);
  const viz::TrajectoryStyle ts;
  std::vector<viz::LegendEntry> legend = {
      {"predicted modes", ts.colour},
      {"(width: probability)", {255, 255, 255}},
      {"1-sigma per step", {220, 170, 230}, viz::LegendEntry::Mark::kEllipse},
      {"true future", kTrueFutureColour, viz::LegendEntry::Mark::kDashed},
      {"true end", kTrueFutureColour, viz::LegendEntry::Mark::kCross},
      {"tracked agent", kAgentColour, viz::LegendEntry::Mark::kBox},
      {"ego", {60, 60, 60}, viz::LegendEntry::Mark::kBox}};
  for (const auto& e : viz::MapClassLegend()) legend.push_back(e);
  return viz::FramePanel(c, title, legend);
}

}  // namespace

nlohmann::json DrawRunFigures(const FigureInputs& in) {
  nlohmann::json out = nlohmann::json::object();
  if (in.maps.empty()) return out;
  fs::create_directories(in.out_dir);
  DriveTruth truth(in.dataroot, in.version);

  // The frame: a map from the middle half of the run with the most elements, among the
  // maps a prediction was made with (under load the predictor can skip a map: a frame
  // chosen by its elements alone then had no prediction to draw).
  std::unordered_set<int64_t> predicted_with;
  for (const auto& p : in.predictions) predicted_with.insert(p.map_stamp_ns);
  auto usable = [&](size_t i) {
    return truth.SceneAt(in.maps[i].stamp_ns) >= 0 &&
           (predicted_with.empty() || predicted_with.count(in.maps[i].stamp_ns) > 0);
  };
  size_t chosen = in.maps.size() / 2;
  bool found = usable(chosen);
  for (size_t i = in.maps.size() / 4; i < 3 * in.maps.size() / 4; ++i)
    if (usable(i) && (!found || in.maps[i].elements.size() > in.maps[chosen].elements.size())) {
      chosen = i;
      found = true;
    }
  const VectorMap& map = in.maps[chosen];
  const int scene = truth.SceneAt(map.stamp_ns);
  if (scene < 0) return out;

  const auto gt = truth.GroundTruth(scene, map.ego_pose);
  const std::string map_png = in.out_dir + "/map_gt_vs_online.png";
  cv::imwrite(map_png, viz::SideBySide(
                           {viz::MapPanel(gt, nullptr, viz::BevView(), "ground truth", false),
                            viz::MapPanel(map.elements, &gt, viz::BevView(), "online map", true)}));
  out["map_gt_vs_online"] = map_png;

  if (const PredictionSet* set = PredictionFor(in.predictions, map.stamp_ns)) {
    const std::string p = in.out_dir + "/prediction_modes.png";
    cv::imwrite(p, PredictionPanel(truth, scene, map, *set, "ego: predicted modes vs true future"));
    out["prediction_modes"] = p;
  }

  // Where map uncertainty changed a prediction most: the agent whose most
  // probable endpoints differ most between the two runs (same map, same t0).
  if (!in.predictions_without_uncertainty.empty()) {
    std::unordered_map<int64_t, const PredictionSet*> without;
    for (const auto& p : in.predictions_without_uncertainty) without[p.stamp_ns] = &p;
    double best_shift = 0.0;
    const PredictionSet* best_with = nullptr;
    const PredictionSet* best_without = nullptr;
    uint32_t best_agent = 0;
    const auto& with_sets =
        in.predictions_with_uncertainty.empty() ? in.predictions : in.predictions_with_uncertainty;
    for (const auto& w : with_sets) {
      auto it = without.find(w.stamp_ns);
      if (it == without.end() || w.map_stamp_ns == 0) continue;
      for (const auto& a : w.agents)
        for (const auto& b : it->second->agents) {
          if (a.agent_id != b.agent_id) continue;
          const auto ea = TopEnd(a), eb = TopEnd(b);
          if (ea && eb && (*ea - *eb).norm() > best_shift) {
            best_shift = (*ea - *eb).norm();
            best_with = &w;
            best_without = it->second;
            best_agent = a.agent_id;
          }
        }
    }
    const VectorMap* used = nullptr;
    if (best_with)
      for (const auto& m : in.maps)
        if (m.stamp_ns == best_with->map_stamp_ns) used = &m;
    const int s2 = used ? truth.SceneAt(used->stamp_ns) : -1;
    if (used && s2 >= 0) {
      char shift[64];
      std::snprintf(shift, sizeof(shift), " (moved %.1f m)", best_shift);
      const std::string p = in.out_dir + "/uncertainty_effect.png";
      cv::imwrite(
          p, viz::SideBySide({PredictionPanel(truth, s2, *used, *best_with,
                                              std::string("with map unc.") + shift, {best_agent}),
                              PredictionPanel(truth, s2, *used, *best_without, "without map unc.",
                                              {best_agent})}));
      out["uncertainty_effect"] = p;
      out["uncertainty_effect_shift_m"] = best_shift;
    }
  }

  // The animation: online map with ellipses and the predictions, frame by frame, as an MJPG
  // file and as numbered JPEG frames (what a browser can show: the HTML report's flip-book).
  const std::string avi = in.out_dir + "/drive.avi";
  const std::string frames_dir = in.out_dir + "/animation";
  fs::create_directories(frames_dir);
  cv::VideoWriter video;
  const size_t stride =
      std::max<size_t>(1, in.maps.size() / static_cast<size_t>(in.max_animation_frames));
  std::unordered_map<int64_t, const PredictionSet*> by_map;
  for (const auto& p : in.predictions)
    if (!by_map.count(p.map_stamp_ns)) by_map[p.map_stamp_ns] = &p;
  int frames = 0;
  for (size_t i = 0; i < in.maps.size(); i += stride) {
    const VectorMap& m = in.maps[i];
    const int sc = truth.SceneAt(m.stamp_ns);
    if (sc < 0) continue;
    viz::BevCanvas c;
    viz::DrawGrid(c);
    viz::DrawMap(c, m.elements);
    DrawAgents(c, truth.TracksAt(sc, m.stamp_ns), m.ego_pose);
    viz::DrawEgo(c);
    if (auto it = by_map.find(m.stamp_ns); it != by_map.end())
      for (const auto& a : it->second->agents) viz::DrawPrediction(c, a, m.ego_pose);
    char title[96];
    std::snprintf(title, sizeof(title), "t = %.1f s",
                  1e-9 * (m.stamp_ns - in.maps.front().stamp_ns));
    c.Title(title);
    viz::DrawScaleBar(c);
    if (!video.isOpened()) {
      video.open(avi, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), in.animation_fps,
                 c.image().size());
      if (!video.isOpened()) break;
    }
    video.write(c.image());
    char name[32];
    std::snprintf(name, sizeof(name), "/frame_%04d.jpg", frames);
    cv::imwrite(frames_dir + name, c.image(), {cv::IMWRITE_JPEG_QUALITY, 85});
    ++frames;
  }
  if (frames > 0) {
    out["animation"] = avi;
    out["animation_frames"] = frames;
    out["animation_frames_dir"] = frames_dir;
  }
  return out;
}

}  // namespace mapunc::run
