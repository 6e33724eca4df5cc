#include "metrics/map_evaluator.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace mapunc::metrics {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

Points2 MeansOf(const MapElement& e) {
  Points2 p;
  p.reserve(e.vertices.size());
  for (const auto& v : e.vertices) p.emplace_back(v.x, v.y);
  return p;
}

bool Usable(const MapElement& e) {
  if (e.vertices.empty()) return false;
  for (const auto& v : e.vertices)
    if (!std::isfinite(v.x) || !std::isfinite(v.y)) return false;
  return true;
}

std::string BandName(double lo, double hi) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%g-%g", lo, hi);
  return buf;
}

nlohmann::json Num(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }

nlohmann::json CalibrationJson(const LaplaceCalibration& c) {
  auto one = [](const CalibrationSummary& s) {
    return nlohmann::json{{"coverage_50", Num(s.coverage_50)},
                          {"coverage_90", Num(s.coverage_90)},
                          {"nll", Num(s.nll)},
                          {"mean_z", Num(s.mean_z)},
                          {"count", s.count},
                          {"invalid_scale", s.invalid_scale}};
  };
  nlohmann::json j = one(c.Overall());
  j["x"] = one(c.Axis(0));
  j["y"] = one(c.Axis(1));
  return j;
}

nlohmann::json ScoreJson(const ScoreSplit& s) {
  return {{"matched_mean", Num(s.matched.Mean())},
          {"unmatched_mean", Num(s.unmatched.Mean())},
          {"matched_count", s.matched.count},
          {"unmatched_count", s.unmatched.count}};
}

nlohmann::json ApJson(const ApSummary& s, const std::vector<double>& thresholds) {
  nlohmann::json ap = nlohmann::json::object(), by_thr = nlohmann::json::object(),
                 counts = nlohmann::json::object();
  for (int c = 0; c < kNumMapClasses; ++c) {
    if (c == static_cast<int>(MapClass::kCenterline) && s.num_gt[c] == 0) continue;
    ap[kMapClassNames[c]] = Num(s.ap[c]);
    nlohmann::json t = nlohmann::json::object();
    for (size_t i = 0; i < thresholds.size(); ++i) {
      char key[32];
      std::snprintf(key, sizeof(key), "%.1f", thresholds[i]);
      t[key] = Num(s.ap_by_threshold[c].empty() ? kNaN : s.ap_by_threshold[c][i]);
    }
    by_thr[kMapClassNames[c]] = t;
    counts[kMapClassNames[c]] = {{"gt", s.num_gt[c]}, {"pred", s.num_pred[c]}};
  }
  return {{"mAP", Num(s.map)}, {"mAP_with_centerline", Num(s.map_with_centerline)},
          {"AP", ap},          {"AP_by_threshold", by_thr},
          {"counts", counts},  {"frames", s.frames}};
}

}  // namespace

double ElementConfidence(const MapElement& element) {
  return element.score * element.class_probs[static_cast<int>(element.Label())];
}

double MeanStat::Mean() const { return count > 0 ? sum / static_cast<double>(count) : kNaN; }

MapEvaluator::MapEvaluator(MapEvalOptions options) : options_(std::move(options)) {
  const auto& thr = options_.ap.thresholds_m;
  const auto it = std::find(thr.begin(), thr.end(), options_.calibration_threshold_m);
  if (it == thr.end())
    throw std::invalid_argument("calibration threshold must be one of the AP thresholds");
  calibration_index_ = static_cast<size_t>(it - thr.begin());
  overall_ = NewApSet();
  report_.thresholds_m = thr;
  const auto& edges = options_.distance_band_edges_m;
  for (size_t i = 0; i + 1 < edges.size(); ++i)
    report_.distance_bands.push_back(BandName(edges[i], edges[i + 1]));
}

MapEvaluator::ApSet MapEvaluator::NewApSet() const {
  ApSet set;
  for (int c = 0; c < kNumMapClasses; ++c) set.classes.emplace_back(options_.ap.thresholds_m);
  return set;
}

const std::string* MapEvaluator::BandOf(double x, double y) const {
  const auto& edges = options_.distance_band_edges_m;
  const double dist = std::hypot(x, y);
  for (size_t i = 0; i + 1 < edges.size(); ++i)
    if (dist >= edges[i] && dist < edges[i + 1]) return &report_.distance_bands[i];
  return nullptr;
}

void MapEvaluator::AddScaleStats(const MapElement& element, const std::string& condition) {
  const int cls = static_cast<int>(element.Label());
  const auto& edges = options_.distance_band_edges_m;
  auto& by_cond_class = report_.b_by_condition_class[condition];
  for (const auto& v : element.vertices) {
    if (!std::isfinite(v.b_x) || !std::isfinite(v.b_y)) continue;
    const double b = 0.5 * (v.b_x + v.b_y);  // mean over the two axes of the vertex
    report_.b_by_condition[condition].Add(b);
    report_.b_by_class[cls].Add(b);
    by_cond_class[cls].Add(b);
    const double dist = std::hypot(v.x, v.y);
    for (size_t i = 0; i + 1 < edges.size(); ++i) {
      if (dist >= edges[i] && dist < edges[i + 1]) {
        report_.b_by_distance[report_.distance_bands[i]].Add(b);
        break;
      }
    }
  }
}

void MapEvaluator::AddFrame(const VectorMap& prediction,
                            const std::vector<MapElement>& ground_truth,
                            const std::string& condition) {
  auto cond_it = by_condition_.find(condition);
  if (cond_it == by_condition_.end()) cond_it = by_condition_.emplace(condition, NewApSet()).first;
  ApSet& cond_set = cond_it->second;
  ++overall_.frames;
  ++cond_set.frames;
  LaplaceCalibration& cond_calibration = report_.calibration_by_condition[condition];

  for (int c = 0; c < kNumMapClasses; ++c) {
    std::vector<const MapElement*> preds;
    std::vector<SampledLine> pred_lines, gt_lines;
    std::vector<double> confidences;
    std::vector<const MapElement*> gts;
    for (const auto& e : prediction.elements) {
      if (static_cast<int>(e.Label()) != c) continue;
      if (!Usable(e)) {
        ++report_.skipped_elements;
        continue;
      }
      preds.push_back(&e);
      pred_lines.push_back(SampleForAp(MeansOf(e), e.closed, options_.ap));
      confidences.push_back(ElementConfidence(e));
      AddScaleStats(e, condition);
    }
    for (const auto& g : ground_truth) {
      if (static_cast<int>(g.Label()) != c || g.vertices.empty()) continue;
      gts.push_back(&g);
      gt_lines.push_back(SampleForAp(MeansOf(g), g.closed, options_.ap));
    }
    const Eigen::MatrixXd scores = ChamferScoreMatrix(pred_lines, gt_lines, options_.ap.buffer_m);
    const std::vector<FrameMatch> matches = overall_.classes[c].AddScoredFrame(scores, confidences);
    cond_set.classes[c].AddScoredFrame(scores, confidences);

    const FrameMatch& m = matches[calibration_index_];
    for (size_t i = 0; i < preds.size(); ++i) {
      report_.score.Add(preds[i]->score, m.true_positive[i]);
      report_.score_by_class[c].Add(preds[i]->score, m.true_positive[i]);
      if (!m.true_positive[i]) continue;
      ++report_.matched_elements;
      const MapElement& p = *preds[i];
      const Points2 truth =
          CorrespondingGroundTruth(MeansOf(p), p.closed, MeansOf(*gts[m.matched_gt[i]]));
      for (size_t k = 0; k < truth.size(); ++k) {
        report_.calibration.AddVertex(truth[k], p.vertices[k]);
        report_.calibration_by_class[c].AddVertex(truth[k], p.vertices[k]);
        cond_calibration.AddVertex(truth[k], p.vertices[k]);
        if (const std::string* band = BandOf(p.vertices[k].x, p.vertices[k].y))
          report_.calibration_by_distance[*band].AddVertex(truth[k], p.vertices[k]);
        if (options_.on_calibrated_vertex)
          options_.on_calibrated_vertex(CalibratedVertex{prediction.stamp_ns,
                                                         static_cast<MapClass>(c), &condition, k,
                                                         truth.size(), truth[k], &p.vertices[k]});
      }
      const Points2 gt_points = MeansOf(*gts[m.matched_gt[i]]);
      for (const auto& v : p.vertices) {
        const Eigen::Vector2d mu(v.x, v.y);
        const Eigen::Vector2d nearest =
            PointAtArcLength(gt_points, p.closed, ArcLengthOfNearest(gt_points, p.closed, mu));
        report_.calibration_nearest.AddVertex(nearest, v);
      }
    }
  }
}

ApSummary MapEvaluator::Summarize(const ApSet& set) const {
  ApSummary s;
  s.frames = set.frames;
  double sum = 0.0;
  int n = 0;
  for (int c = 0; c < kNumMapClasses; ++c) {
    const ClassApAccumulator& acc = set.classes[c];
    s.ap[c] = acc.MeanAp();
    s.num_gt[c] = acc.NumGroundTruth();
    s.num_pred[c] = acc.NumPredictions();
    for (size_t t = 0; t < acc.Thresholds().size(); ++t) s.ap_by_threshold[c].push_back(acc.Ap(t));
  }
  for (MapClass cls : kMapApClasses) {
    const int c = static_cast<int>(cls);
    if (s.num_gt[c] == 0) continue;
    sum += s.ap[c];
    ++n;
  }
  s.map = n > 0 ? sum / n : kNaN;
  const int cl = static_cast<int>(MapClass::kCenterline);
  s.map_with_centerline = (n > 0 && s.num_gt[cl] > 0) ? (sum + s.ap[cl]) / (n + 1) : kNaN;
  return s;
}

MapEvalReport MapEvaluator::Report() const {
  MapEvalReport r = report_;
  r.ap = Summarize(overall_);
  for (const auto& [cond, set] : by_condition_) r.ap_by_condition[cond] = Summarize(set);
  return r;
}

nlohmann::json ToJson(const MapEvalReport& r) {
  nlohmann::json j = ApJson(r.ap, r.thresholds_m);
  j["thresholds_m"] = r.thresholds_m;
  j["calibration"] = CalibrationJson(r.calibration);
  j["calibration"]["matched_elements"] = r.matched_elements;
  j["calibration_nearest"] = CalibrationJson(r.calibration_nearest);
  nlohmann::json cal_dist = nlohmann::json::object();
  for (const auto& [band, cal] : r.calibration_by_distance) cal_dist[band] = CalibrationJson(cal);
  j["calibration_by_distance"] = cal_dist;
  nlohmann::json cal_class = nlohmann::json::object();
  for (int c = 0; c < kNumMapClasses; ++c)
    if (r.calibration_by_class[c].Overall().count > 0)
      cal_class[kMapClassNames[c]] = CalibrationJson(r.calibration_by_class[c]);
  j["calibration_by_class"] = cal_class;
  j["skipped_elements"] = r.skipped_elements;
  j["score"] = ScoreJson(r.score);
  nlohmann::json score_class = nlohmann::json::object();
  for (int c = 0; c < kNumMapClasses; ++c)
    if (r.score_by_class[c].matched.count + r.score_by_class[c].unmatched.count > 0)
      score_class[kMapClassNames[c]] = ScoreJson(r.score_by_class[c]);
  j["score_by_class"] = score_class;

  nlohmann::json bd = nlohmann::json::object();
  for (const auto& band : r.distance_bands) {
    const auto it = r.b_by_distance.find(band);
    bd[band] = Num(it == r.b_by_distance.end() ? kNaN : it->second.Mean());
  }
  j["b_by_distance"] = bd;
  nlohmann::json bc = nlohmann::json::object();
  for (const auto& [cond, stat] : r.b_by_condition) bc[cond] = Num(stat.Mean());
  j["b_by_condition"] = bc;
  nlohmann::json bcls = nlohmann::json::object();
  for (int c = 0; c < kNumMapClasses; ++c)
    if (r.b_by_class[c].count > 0) bcls[kMapClassNames[c]] = Num(r.b_by_class[c].Mean());
  j["b_by_class"] = bcls;
  nlohmann::json bcc = nlohmann::json::object();
  for (const auto& [cond, stats] : r.b_by_condition_class) {
    nlohmann::json per = nlohmann::json::object();
    for (int c = 0; c < kNumMapClasses; ++c)
      if (stats[c].count > 0) per[kMapClassNames[c]] = Num(stats[c].Mean());
    bcc[cond] = per;
  }
  j["b_by_condition_class"] = bcc;

  nlohmann::json by_cond = nlohmann::json::object();
  for (const auto& [cond, summary] : r.ap_by_condition) {
    nlohmann::json c = ApJson(summary, r.thresholds_m);
    const auto it = r.calibration_by_condition.find(cond);
    if (it != r.calibration_by_condition.end()) c["calibration"] = CalibrationJson(it->second);
    by_cond[cond] = c;
  }
  j["by_condition"] = by_cond;
  return j;
}

std::string FormatTable(const MapEvalReport& r) {
  std::ostringstream os;
  char line[256];
  auto f = [](double v) {
    char b[32];
    if (std::isfinite(v))
      std::snprintf(b, sizeof(b), "%.3f", v);
    else
      std::snprintf(b, sizeof(b), "  -  ");
    return std::string(b);
  };
  os << "Map AP (Chamfer, MapTR protocol), " << r.ap.frames << " frames\n";
  std::snprintf(line, sizeof(line), "  %-13s %6s %6s %6s %6s %7s %7s\n", "class", "AP@0.5",
                "AP@1.0", "AP@1.5", "AP", "#gt", "#pred");
  os << line;
  for (int c = 0; c < kNumMapClasses; ++c) {
    if (c == static_cast<int>(MapClass::kCenterline) && r.ap.num_gt[c] == 0) continue;
    std::string t[3];
    for (int i = 0; i < 3; ++i)
      t[i] = i < static_cast<int>(r.ap.ap_by_threshold[c].size()) ? f(r.ap.ap_by_threshold[c][i])
                                                                  : f(kNaN);
    std::snprintf(line, sizeof(line), "  %-13s %6s %6s %6s %6s %7lld %7lld\n", kMapClassNames[c],
                  t[0].c_str(), t[1].c_str(), t[2].c_str(), f(r.ap.ap[c]).c_str(),
                  static_cast<long long>(r.ap.num_gt[c]), static_cast<long long>(r.ap.num_pred[c]));
    os << line;
  }
  os << "  mAP = " << f(r.ap.map) << "   mAP_with_centerline = " << f(r.ap.map_with_centerline)
     << "\n";
  for (const auto& [cond, s] : r.ap_by_condition)
    os << "  " << cond << ": mAP = " << f(s.map) << " (" << s.frames << " frames)\n";

  os << "\nCalibration over " << r.matched_elements << " matched elements (TP at 1.0 m)\n";
  std::snprintf(line, sizeof(line), "  %-8s %8s %8s %8s %8s %9s\n", "axis", "cov50", "cov90", "nll",
                "mean_z", "coords");
  os << line;
  auto cal_row = [&](const char* name, const CalibrationSummary& s) {
    std::snprintf(line, sizeof(line), "  %-8s %8s %8s %8s %8s %9lld\n", name,
                  f(s.coverage_50).c_str(), f(s.coverage_90).c_str(), f(s.nll).c_str(),
                  f(s.mean_z).c_str(), static_cast<long long>(s.count));
    os << line;
  };
  cal_row("x", r.calibration.Axis(0));
  cal_row("y", r.calibration.Axis(1));
  cal_row("overall", r.calibration.Overall());
  cal_row("nearest", r.calibration_nearest.Overall());
  for (const auto& band : r.distance_bands) {
    const auto it = r.calibration_by_distance.find(band);
    if (it != r.calibration_by_distance.end()) cal_row((band + " m").c_str(), it->second.Overall());
  }
  os << "  (calibrated: cov50 0.500, cov90 0.900, mean_z 1.000; 'nearest' is a diagnostic: each\n"
        "   vertex against the nearest point of its ground truth, without along-line error)\n";

  std::snprintf(line, sizeof(line),
                "\nMean score (at 1.0 m): matched %s (%lld elements), unmatched %s (%lld)\n",
                f(r.score.matched.Mean()).c_str(), static_cast<long long>(r.score.matched.count),
                f(r.score.unmatched.Mean()).c_str(),
                static_cast<long long>(r.score.unmatched.count));
  os << line;
  os << "\nMean b (m) by distance band:";
  for (const auto& band : r.distance_bands) {
    const auto it = r.b_by_distance.find(band);
    os << "  " << band << " m: " << f(it == r.b_by_distance.end() ? kNaN : it->second.Mean());
  }
  os << "\nMean b (m) by condition:";
  for (const auto& [cond, s] : r.b_by_condition) os << "  " << cond << ": " << f(s.Mean());
  os << "\nMean b (m) by class:";
  for (int c = 0; c < kNumMapClasses; ++c)
    if (r.b_by_class[c].count > 0)
      os << "  " << kMapClassNames[c] << ": " << f(r.b_by_class[c].Mean());
  os << "\n";
  for (const auto& [cond, stats] : r.b_by_condition_class) {
    os << "  " << cond << ":";
    for (int c = 0; c < kNumMapClasses; ++c)
      if (stats[c].count > 0) os << "  " << kMapClassNames[c] << " " << f(stats[c].Mean());
    os << "\n";
  }
  return os.str();
}

}  // namespace mapunc::metrics
