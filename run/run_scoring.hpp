// The scored part of RUN_DIR/summary.json: `mapunc eval map` and `mapunc
// eval prediction` on the recording, the ablation rows and the figures.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "run/recording_readback.hpp"
#include "run/run_options.hpp"
#include "run/supervision_outcome.hpp"

namespace mapunc::run {

/// Nothing to score after Ctrl-C, or when the services never ran (a start-up
/// failure: nothing was recorded).
bool WorthScoring(const SupervisionOutcome& live, const RecordedTraffic& rec);

/// Why the recording holds no map to score (no camera images on the drive, or the mapper
/// published none), or empty when it holds maps.
std::string WhyNoMaps(const RecordedTraffic& rec);

/// Adds to *summary: map (or map_error), prediction (or prediction_error;
/// with the ablation rows and change_pct unless o.ablation is false, or
/// prediction.ablation_error; prediction.note when no prediction was made with a map),
/// figures (or figures_error) when o.figures. A recording without maps is not given to
/// `mapunc eval map`: map_error says why there are none.
void ScoreRun(const RunOptions& o, const std::string& bag_path, const RecordedTraffic& rec,
              nlohmann::json* summary);

}  // namespace mapunc::run
