// The predictor core rerun offline on the inputs a live predictor used: the
// recorded tracks and ego states build the same 2 s histories, and each
// prediction the service published is remade from the map and tracks it names
// ([map stamp, tracks stamp]). Changing only PredictorOptions (e.g.
// use_map_uncertainty = false) then gives the ablation on exactly the same
// maps, with nothing else changed.
#pragma once

#include <cstdint>
#include <vector>

#include "common/agent_types.hpp"
#include "common/map_types.hpp"
#include "prediction/predictor_options.hpp"

namespace mapunc::pipeline {

struct PredictionRequest {
  int64_t stamp_ns = 0;         // t0 of the live prediction
  int64_t map_stamp_ns = 0;     // 0: the live predictor had no map (kinematic fallback)
  int64_t tracks_stamp_ns = 0;
};

struct OfflinePredictionInputs {
  std::vector<TrackedObjects> tracks;
  std::vector<EgoState> ego;
  std::vector<VectorMap> maps;
  std::vector<PredictionRequest> requests;
  bool predict_ego = true;
  uint32_t ego_track_id = 0xFFFFFFFFu;
  double ego_length_m = 4.084, ego_width_m = 1.73;  // nuScenes ego vehicle
};

struct OfflinePredictionCounts {
  int64_t made = 0;
  int64_t map_missing = 0;  // the named map was not recorded: kinematic fallback used
};

/// One PredictionSet per request, in request order (sorted by tracks stamp).
std::vector<PredictionSet> RerunPredictor(const OfflinePredictionInputs& inputs,
                                          const prediction::PredictorOptions& options,
                                          OfflinePredictionCounts* counts = nullptr);

}  // namespace mapunc::pipeline
