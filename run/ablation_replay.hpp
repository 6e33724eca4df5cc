// The ablation of `mapunc run`: the predictor service's own engine
// (prediction/prediction_engine.hpp, the service without DDS) replayed
// on a recording, with the map each live prediction named ([map stamp, tracks
// stamp] in header.input_stamps_ns) fed just before the tracks it named,
// whenever that map was recorded; ego states and tracks in their recorded order. Changing only
// use_map_uncertainty then gives the "without" row on exactly the same maps.
#pragma once

#include <cstdint>
#include <unordered_map>
#include <vector>

#include "common/agent_types.hpp"
#include "prediction/prediction_engine.hpp"
#include "prediction/predictor_options.hpp"
#include "recording/bag.hpp"

namespace mapunc::run {

struct ReplayResult {
  std::vector<PredictionSet> sets;  // one per live prediction whose tracks were recorded
  std::vector<bool> map_used;
  int64_t maps_missing = 0;  // a named map that was not recorded
  int64_t rejected = 0;      // recorded samples the adapters refused
};

/// `live_map_of_tracks`: tracks stamp -> map stamp the live predictor used (0: none).
ReplayResult ReplayPredictor(const BagReader& bag, const prediction::PredictorOptions& predictor,
                             const prediction::EngineOptions& engine_options,
                             const std::unordered_map<int64_t, int64_t>& live_map_of_tracks);

}  // namespace mapunc::run
