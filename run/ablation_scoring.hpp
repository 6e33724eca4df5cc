// The ablation's rows of the summary: the predictor engine replayed on the
// recording (ablation_replay.hpp) once without and once with map uncertainty,
// every other option from configs/predictor.yaml; each stored as
// RUN_DIR/predictions_<tag>.db3 and scored like the live predictions.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "run/recording_readback.hpp"
#include "run/run_options.hpp"

namespace mapunc::run {

/// {"without_map_uncertainty": <eval prediction JSON + replay facts>,
///  "offline_with_map_uncertainty": ...}; a row is null when its evaluation
/// failed. Throws when the predictor config or the recording cannot be read.
nlohmann::json ScoreAblation(const RunOptions& o, const std::string& bag_path,
                             const RecordedTraffic& rec);

/// (with - without) / without * 100 of `key`; NaN when either is missing,
/// not a number, or without is 0.
double ChangePercent(const nlohmann::json& with, const nlohmann::json& without, const char* key);

}  // namespace mapunc::run
