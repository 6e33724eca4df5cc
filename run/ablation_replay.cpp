#include "run/ablation_replay.hpp"

#include "common/map_types.hpp"
#include "dds/adapters.hpp"
#include "dds/bag_io.hpp"
#include "dds/topic_registry.hpp"

namespace mapunc::run {

ReplayResult ReplayPredictor(const BagReader& bag, const prediction::PredictorOptions& predictor,
                             const prediction::EngineOptions& engine_options,
                             const std::unordered_map<int64_t, int64_t>& live_map_of_tracks) {
  ReplayResult r;
  prediction::PredictionEngine engine(predictor, engine_options);
  struct StoredMap {
    VectorMap map;
    bool valid = true;
  };
  std::unordered_map<int64_t, StoredMap> maps;
  int64_t fed_map = 0;
  msg::ProbVectorMap map_msg;
  msg::EgoState ego_msg;
  msg::TrackedObjects tracks_msg;
  // Every map first: the live predictor holds a tracks message until the next
  // map arrives, so the map a prediction names is recorded after its tracks.
  bag.ForEach(dds::kMapTopic, [&](const BagMessage& m) {
    StoredMap s;
    if (dds::DeserializeSample(m.data, &map_msg) && dds::FromMsg(map_msg, &s.map, &s.valid).ok())
      maps[s.map.stamp_ns] = std::move(s);
    else
      ++r.rejected;
  });
  bag.ForEach("", [&](const BagMessage& m) {
    if (m.topic == dds::kEgoStateTopic) {
      EgoState e;
      if (dds::DeserializeSample(m.data, &ego_msg) && dds::FromMsg(ego_msg, &e).ok())
        engine.OnEgo(e);
      else
        ++r.rejected;
    } else if (m.topic == dds::kTracksTopic) {
      TrackedObjects t;
      if (!dds::DeserializeSample(m.data, &tracks_msg) || !dds::FromMsg(tracks_msg, &t).ok()) {
        ++r.rejected;
        return;
      }
      auto live = live_map_of_tracks.find(t.stamp_ns);
      if (live != live_map_of_tracks.end() && live->second != 0 && live->second != fed_map) {
        auto it = maps.find(live->second);
        if (it != maps.end()) {
          engine.OnMap(it->second.map, it->second.valid);
          fed_map = live->second;
        } else {
          ++r.maps_missing;
        }
      }
      prediction::EngineOutput out = engine.OnTracks(t);
      if (live == live_map_of_tracks.end()) return;  // the live predictor made none here
      r.map_used.push_back(out.map_used);
      r.sets.push_back(std::move(out.set));
    }
  });
  return r;
}

}  // namespace mapunc::run
