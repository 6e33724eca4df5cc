// The map evaluation as one accumulator: feed (predicted map, ground truth, condition) frame by
// frame, then read the report: Chamfer AP per class and mAP (MapTR protocol, chamfer_ap.hpp),
// Laplace calibration over matched elements (calibration.hpp) and mean b by distance band,
// condition and class. No I/O: the `mapunc eval map` command reads drives and recordings.
#pragma once

#include <array>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "common/map_types.hpp"
#include "metrics/calibration.hpp"
#include "metrics/chamfer_ap.hpp"

namespace mapunc::metrics {

/// One vertex that entered the calibration: the predicted vertex and its ground-truth point.
/// The pointers are valid during the callback only.
struct CalibratedVertex {
  int64_t stamp_ns = 0;  // of the map
  MapClass cls = MapClass::kDivider;
  const std::string* condition = nullptr;
  size_t index = 0;  // vertex k of the element
  size_t count = 0;  // vertices of the element
  Eigen::Vector2d truth{0, 0};
  const MapVertex* predicted = nullptr;
};

struct MapEvalOptions {
  ChamferApOptions ap;
  double calibration_threshold_m = 1.0;  // elements matched at this threshold are calibrated
  std::vector<double> distance_band_edges_m{0.0, 10.0, 20.0, 30.0};
  // Called for every calibrated vertex (diagnosis of the b model); may be empty.
  std::function<void(const CalibratedVertex&)> on_calibrated_vertex;
};

/// The classes mAP averages over (MapTR): divider, ped_crossing, boundary.
constexpr std::array<MapClass, 3> kMapApClasses{MapClass::kDivider, MapClass::kPedCrossing,
                                                MapClass::kBoundary};

/// A predicted element's class is its most probable class; its confidence is the detection
/// score times that class's probability.
double ElementConfidence(const MapElement& element);

struct MeanStat {
  double sum = 0.0;
  int64_t count = 0;
  void Add(double v) { sum += v, ++count; }
  double Mean() const;  // NaN when empty
};

/// Detection scores (MapElement::score) of predicted elements split by whether they match a
/// ground-truth element at the calibration threshold (1.0 m): an honest mapper scores what it
/// invents lower than what it finds.
struct ScoreSplit {
  MeanStat matched, unmatched;
  void Add(double score, bool is_matched) { (is_matched ? matched : unmatched).Add(score); }
};

struct ApSummary {
  int64_t frames = 0;
  std::array<double, kNumMapClasses> ap{};                          // mean over thresholds
  std::array<std::vector<double>, kNumMapClasses> ap_by_threshold;  // per threshold
  std::array<int64_t, kNumMapClasses> num_gt{};
  std::array<int64_t, kNumMapClasses> num_pred{};
  double map = 0.0;                  // mean AP over kMapApClasses that have ground truth
  double map_with_centerline = 0.0;  // the same including centerline; NaN without centerline GT
};

struct MapEvalReport {
  std::vector<double> thresholds_m;
  std::vector<std::string> distance_bands;  // "0-10", "10-20", ...
  ApSummary ap;
  std::map<std::string, ApSummary> ap_by_condition;
  LaplaceCalibration calibration;
  std::array<LaplaceCalibration, kNumMapClasses> calibration_by_class;
  std::map<std::string, LaplaceCalibration> calibration_by_condition;
  // Diagnostic only: each predicted vertex against the nearest point of the matched ground
  // truth (no along-line error), to tell position errors from extent/spacing errors.
  LaplaceCalibration calibration_nearest;
  // Calibration by distance band of the vertex mean from the ego (same bands as b).
  std::map<std::string, LaplaceCalibration> calibration_by_distance;
  int64_t matched_elements = 0;
  // Scores of matched and unmatched predictions (at the calibration threshold), over all
  // classes and per predicted class.
  ScoreSplit score;
  std::array<ScoreSplit, kNumMapClasses> score_by_class;
  int64_t skipped_elements = 0;  // predictions without vertices or with non-finite values
  std::map<std::string, MeanStat> b_by_distance;
  std::map<std::string, MeanStat> b_by_condition;
  std::array<MeanStat, kNumMapClasses> b_by_class;
  std::map<std::string, std::array<MeanStat, kNumMapClasses>> b_by_condition_class;
};

class MapEvaluator {
 public:
  /// Throws std::invalid_argument when calibration_threshold_m is not one of the AP thresholds.
  explicit MapEvaluator(MapEvalOptions options = {});

  /// One frame: the predicted map and the ground truth in the same (ego) frame.
  void AddFrame(const VectorMap& prediction, const std::vector<MapElement>& ground_truth,
                const std::string& condition);

  MapEvalReport Report() const;

 private:
  struct ApSet {
    int64_t frames = 0;
    std::vector<ClassApAccumulator> classes;
  };
  ApSet NewApSet() const;
  ApSummary Summarize(const ApSet& set) const;
  void AddScaleStats(const MapElement& element, const std::string& condition);
  /// The distance band of an ego-frame point, or nullptr beyond the last band.
  const std::string* BandOf(double x, double y) const;

  MapEvalOptions options_;
  size_t calibration_index_ = 0;
  ApSet overall_;
  std::map<std::string, ApSet> by_condition_;
  MapEvalReport report_;  // the parts that accumulate directly
};

/// The report as the JSON contract of `mapunc eval map` (docs/evaluation.md).
nlohmann::json ToJson(const MapEvalReport& report);
/// A readable table of the same figures.
std::string FormatTable(const MapEvalReport& report);

}  // namespace mapunc::metrics
