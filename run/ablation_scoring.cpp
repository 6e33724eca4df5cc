#include "run/ablation_scoring.hpp"

#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <unordered_map>

#include "dds/bag_io.hpp"
#include "dds/topic_registry.hpp"
#include "predictor_service/service_options.hpp"
#include "recording/bag.hpp"
#include "run/ablation_replay.hpp"
#include "run/evaluation_subcommands.hpp"

namespace mapunc::run {

using nlohmann::json;

json ScoreAblation(const RunOptions& o, const std::string& bag_path, const RecordedTraffic& rec) {
  json result;
  BagReader bag(bag_path);
  std::unordered_map<int64_t, int64_t> live_map_of_tracks;
  for (const auto& q : rec.predictions) live_map_of_tracks[q.tracks_stamp_ns] = q.map_stamp_ns;
  const auto config =
      predictor_service::LoadPredictorServiceConfig(o.config_dir + "/predictor.yaml");
  std::map<std::string, std::unique_ptr<BackgroundSubcommand>> evals;
  std::map<std::string, json> facts;
  for (bool use_unc : {false, true}) {
    auto predictor = config.predictor;
    predictor.use_map_uncertainty = use_unc;
    const ReplayResult made = ReplayPredictor(bag, predictor, config.engine, live_map_of_tracks);
    const std::string tag = use_unc ? "offline_with_map_uncertainty" : "without_map_uncertainty";
    const std::string path = o.out + "/predictions_" + tag + ".db3";
    {
      BagWriter out(path);
      dds::AddRegisteredTopic(out, dds::kPredictionsTopic);
      int64_t bad = 0;
      for (size_t i = 0; i < made.sets.size(); ++i)
        if (!dds::WritePredictions(out, made.sets[i], use_unc && made.map_used[i],
                                   made.sets[i].stamp_ns)
                 .ok())
          ++bad;
      if (bad)
        std::fprintf(stderr, "mapunc run: %lld offline prediction sets not stored\n",
                     static_cast<long long>(bad));
    }
    evals[tag] = StartEvalPrediction(o, path, tag);
    facts[tag] = {{"recording", path},
                  {"sets", made.sets.size()},
                  {"maps_missing", made.maps_missing},
                  {"inputs_rejected", made.rejected}};
  }
  for (auto& [tag, eval] : evals) {
    json j = FinishEvalPrediction(o, *eval, tag);
    if (!j.is_null()) j.update(facts[tag]);
    result[tag] = j;
  }
  return result;
}

double ChangePercent(const json& with, const json& without, const char* key) {
  if (!with.is_object() || !without.is_object() || !with.contains(key) || !without.contains(key) ||
      !with[key].is_number() || !without[key].is_number())
    return std::nan("");
  const double w = with[key], wo = without[key];
  return wo != 0.0 ? 100.0 * (w - wo) / wo : std::nan("");
}

}  // namespace mapunc::run
