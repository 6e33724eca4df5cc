#include "pipeline/offline_prediction.hpp"

#include <algorithm>
#include <cmath>
#include <unordered_map>

#include "prediction/agent_history.hpp"
#include "prediction/goal_predictor.hpp"
#include "prediction/map_context.hpp"

namespace mapunc::pipeline {

std::vector<PredictionSet> RerunPredictor(const OfflinePredictionInputs& in,
                                          const prediction::PredictorOptions& options,
                                          OfflinePredictionCounts* counts) {
  OfflinePredictionCounts local;
  OfflinePredictionCounts& c = counts ? *counts : local;
  std::vector<const TrackedObjects*> tracks;
  for (const auto& t : in.tracks) tracks.push_back(&t);
  std::stable_sort(tracks.begin(), tracks.end(),
                   [](auto* a, auto* b) { return a->stamp_ns < b->stamp_ns; });
  std::vector<const EgoState*> ego;
  for (const auto& e : in.ego) ego.push_back(&e);
  std::stable_sort(ego.begin(), ego.end(), [](auto* a, auto* b) { return a->stamp_ns < b->stamp_ns; });
  std::unordered_map<int64_t, const VectorMap*> maps;
  for (const auto& m : in.maps) maps[m.stamp_ns] = &m;
  std::vector<PredictionRequest> requests = in.requests;
  std::stable_sort(requests.begin(), requests.end(), [](const auto& a, const auto& b) {
    return a.tracks_stamp_ns < b.tracks_stamp_ns;
  });

  prediction::AgentHistoryBuffer history(options.history_steps, options.step_s);
  const prediction::GoalPredictor predictor(options);
  prediction::MapContext context;
  int64_t context_stamp = -1;
  size_t next_track = 0, next_ego = 0;
  std::vector<PredictionSet> out;
  out.reserve(requests.size());
  for (const auto& r : requests) {
    while (next_track < tracks.size() && tracks[next_track]->stamp_ns <= r.tracks_stamp_ns)
      history.Update(*tracks[next_track++]);
    while (next_ego < ego.size() && ego[next_ego]->stamp_ns <= r.tracks_stamp_ns) {
      const EgoState& e = *ego[next_ego++];
      if (!in.predict_ego) continue;
      AgentState a;
      a.id = in.ego_track_id;
      a.cls = AgentClass::kVehicle;
      const Pose2 p = e.pose.Planar();
      a.x_m = p.x;
      a.y_m = p.y;
      a.z_m = e.pose.translation.z();
      a.yaw_rad = p.yaw;
      a.vx_mps = e.vx_mps;
      a.vy_mps = e.vy_mps;
      a.length_m = in.ego_length_m;
      a.width_m = in.ego_width_m;
      history.AddState(a, e.stamp_ns);
    }
    history.Expire(r.tracks_stamp_ns);

    const prediction::MapContext* map = nullptr;
    if (r.map_stamp_ns != 0) {
      auto it = maps.find(r.map_stamp_ns);
      if (it == maps.end()) {
        ++c.map_missing;
      } else {
        if (context_stamp != r.map_stamp_ns) {
          context = prediction::MapContext::Build(*it->second, options);
          context_stamp = r.map_stamp_ns;
        }
        map = &context;
      }
    }
    PredictionSet set = predictor.PredictAll(history.TracksAt(r.tracks_stamp_ns), map, r.tracks_stamp_ns);
    set.stamp_ns = r.stamp_ns != 0 ? r.stamp_ns : r.tracks_stamp_ns;
    set.map_stamp_ns = map ? r.map_stamp_ns : 0;
    set.tracks_stamp_ns = r.tracks_stamp_ns;
    out.push_back(std::move(set));
    ++c.made;
  }
  return out;
}

}  // namespace mapunc::pipeline
