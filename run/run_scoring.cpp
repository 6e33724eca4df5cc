#include "run/run_scoring.hpp"

#include <algorithm>
#include <cstdio>
#include <exception>
#include <filesystem>

#include "common/time.hpp"
#include "dds/bag_io.hpp"
#include "recording/bag.hpp"
#include "run/ablation_scoring.hpp"
#include "run/evaluation_subcommands.hpp"
#include "run/json_file.hpp"
#include "run/run_figures.hpp"

namespace mapunc::run {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr const char* kPredictionMethod =
    "with_map_uncertainty: the live mapunc-predictor (use_map_uncertainty from its config); "
    "without_map_uncertainty / offline_with_map_uncertainty: the predictor service's engine "
    "replayed offline on the recording, fed the map and tracks each live prediction named, "
    "with use_map_uncertainty false / true and every other option from the same config";

// The ablation rows and their change into *p; a failure is recorded, not thrown.
void AddAblation(const RunOptions& o, const std::string& bag_path, const RecordedTraffic& rec,
                 json* p) {
  try {
    json a = ScoreAblation(o, bag_path, rec);
    (*p)["without_map_uncertainty"] = a["without_map_uncertainty"];
    (*p)["offline_with_map_uncertainty"] = a["offline_with_map_uncertainty"];
    for (const char* k : {"minADE", "minFDE", "MR"})
      (*p)["change_pct"][k] =
          ChangePercent(a["offline_with_map_uncertainty"], a["without_map_uncertainty"], k);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mapunc run: ablation failed: %s\n", e.what());
    (*p)["ablation_error"] = e.what();
  }
}

// The figures from the recording and the ablation's recordings (when made).
json DrawFigures(const RunOptions& o, const std::string& bag_path) {
  FigureInputs fi;
  fi.dataroot = o.drive;
  fi.version = o.version;
  fi.out_dir = o.out + "/figures";
  BagReader bag(bag_path);
  fi.maps = dds::ReadMaps(bag);
  fi.predictions = dds::ReadPredictions(bag);
  const std::string ablation_bag = o.out + "/predictions_without_map_uncertainty.db3";
  if (fs::exists(ablation_bag)) {
    BagReader ab(ablation_bag);
    fi.predictions_without_uncertainty = dds::ReadPredictions(ab);
  }
  const std::string with_bag = o.out + "/predictions_offline_with_map_uncertainty.db3";
  if (fs::exists(with_bag)) {
    BagReader wb(with_bag);
    fi.predictions_with_uncertainty = dds::ReadPredictions(wb);
  }
  const int64_t figures_start = MonoNowNs();
  json figures = DrawRunFigures(fi);
  std::fprintf(stderr, "mapunc run: figures in %.1f s\n", (MonoNowNs() - figures_start) / 1e9);
  return figures;
}

}  // namespace

std::string WhyNoMaps(const RecordedTraffic& rec) {
  if (!rec.latency.map_inputs.empty()) return "";
  bool images = false;
  for (const auto& [topic, arrivals] : rec.arrivals)
    images = images || (topic.rfind("mapunc/camera/", 0) == 0 && !arrivals.empty());
  return images ? "no map was recorded: the mapper published none (see logs/mapper.log)"
                : "no map was recorded: the drive has no camera images";
}

bool WorthScoring(const SupervisionOutcome& live, const RecordedTraffic& rec) {
  return !live.interrupted &&
         !(live.failed && rec.predictions.empty() && rec.latency.map_inputs.empty());
}

void ScoreRun(const RunOptions& o, const std::string& bag_path, const RecordedTraffic& rec,
              json* summary) {
  json& s = *summary;
  std::fprintf(stderr, "mapunc run: scoring the maps and predictions\n");
  const int64_t score_start = MonoNowNs();
  const std::string no_maps = WhyNoMaps(rec);
  auto eval_map = no_maps.empty() ? StartEvalMap(o, bag_path) : nullptr;
  if (!eval_map) std::fprintf(stderr, "mapunc run: maps not scored: %s\n", no_maps.c_str());
  auto eval_live = StartEvalPrediction(o, bag_path, "live");
  json p = json::object();
  p["method"] = kPredictionMethod;
  if (o.ablation) AddAblation(o, bag_path, rec, &p);
  p["with_map_uncertainty"] = FinishEvalPrediction(o, *eval_live, "live");
  if (!eval_map)
    s["map_error"] = no_maps;
  else if (eval_map->Finish())
    s["map"] = LoadJsonOrNull(EvalMapJsonPath(o));
  else
    s["map_error"] = eval_map->failure();
  if (!rec.predictions.empty() &&
      std::all_of(rec.predictions.begin(), rec.predictions.end(),
                  [](const PredictionInputs& q) { return q.map_stamp_ns == 0; }))
    p["note"] = "no prediction was made with a map: every row is the predictor without one";
  std::fprintf(stderr, "mapunc run: scored in %.1f s\n", (MonoNowNs() - score_start) / 1e9);
  for (const char* k : {"minADE", "minFDE", "MR", "count"})
    if (p["with_map_uncertainty"].is_object() && p["with_map_uncertainty"].contains(k))
      p[k] = p["with_map_uncertainty"][k];
  if (p["with_map_uncertainty"].is_object())
    s["prediction"] = p;
  else
    s["prediction_error"] = eval_live->failure();
  if (o.figures) {
    std::fprintf(stderr, "mapunc run: drawing figures\n");
    try {
      s["figures"] = DrawFigures(o, bag_path);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "mapunc run: figures failed: %s\n", e.what());
      s["figures_error"] = e.what();
    }
  }
}

}  // namespace mapunc::run
