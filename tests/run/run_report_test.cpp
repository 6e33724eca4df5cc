// The table `mapunc run` prints: each figure of the summary in its row, "-"
// (or "not scored") where the summary has none.
#include "run/run_report.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <string>

namespace mapunc::run {
namespace {

using nlohmann::json;

std::string Report(const json& s) {
  char* buf = nullptr;
  size_t size = 0;
  std::FILE* f = open_memstream(&buf, &size);
  PrintRunReport(s, f);
  std::fclose(f);
  std::string out(buf, size);
  std::free(buf);
  return out;
}

json Measured() {
  json s;
  s["rates"]["mapunc/map"] = {{"nominal_hz", 10.0}, {"achieved_hz", 9.96}, {"messages", 60},
                              {"lost", 0},          {"late", 1},           {"dropped", 2}};
  s["latency_ms"]["end_to_end"] = {{"p50", 58.7}, {"p99", 75.9}};
  s["latency_ms"]["mapper"] = {{"p50", 29.5}, {"p99", 47.3}, {"startup_p99", 129.0}};
  s["latency_ms"]["predictor"] = {{"p50", nullptr}, {"p99", nullptr}};
  return s;
}

bool Has(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

TEST(RunReport, PrintsEachTopicsRatesAndCounts) {
  const std::string r = Report(Measured());
  EXPECT_TRUE(Has(
      r, "mapunc/map                             10.00      9.96       60      0      1        2"))
      << r;
}

TEST(RunReport, PrintsLatencyWithTheStartUpP99AndADashForAMissingFigure) {
  const std::string r = Report(Measured());
  EXPECT_TRUE(Has(r, "end_to_end                             58.7     75.9\n")) << r;
  EXPECT_TRUE(Has(r, "mapper                                 29.5     47.3     129.0\n")) << r;
  EXPECT_TRUE(Has(r, "predictor                                 -        -\n")) << r;
}

TEST(RunReport, SaysWhyTheMapsAndPredictionsWereNotScored) {
  json s = Measured();
  s["map_error"] = "no map was recorded: the drive has no camera images";
  s["prediction_error"] = "no prediction of /x.db3 could be scored";
  const std::string r = Report(s);
  EXPECT_TRUE(Has(r, "map: not scored: no map was recorded: the drive has no camera images\n"))
      << r;
  EXPECT_TRUE(Has(r, "not scored: no prediction of /x.db3 could be scored\n")) << r;
}

TEST(RunReport, PrintsThePredictionsNote) {
  json s = Measured();
  s["prediction"]["note"] = "no prediction was made with a map";
  EXPECT_TRUE(Has(Report(s), "(no prediction was made with a map)\n"));
}

TEST(RunReport, SaysTheMapWasNotScoredWhenTheSummaryHasNoMapScores) {
  EXPECT_TRUE(Has(Report(Measured()), "map: not scored\n"));
  json s = Measured();
  s["map"] = {{"mAP", 0.493},
              {"calibration", {{"coverage_50", 0.567}, {"coverage_90", 0.883}, {"nll", 0.528}}}};
  EXPECT_TRUE(Has(Report(s), "map: mAP 0.493  coverage_50 0.567  coverage_90 0.883  NLL 0.528\n"));
}

TEST(RunReport, PrintsEachScoredPredictionRowAndADashForOneThatWasNot) {
  json s = Measured();
  s["prediction"]["with_map_uncertainty"] = {
      {"minADE", 0.158}, {"minFDE", 0.360}, {"MR", 0.033}, {"count", 6787}};
  s["prediction"]["without_map_uncertainty"] = json();  // its evaluation failed
  s["prediction"]["change_pct"] = {{"minADE", -1.5}, {"minFDE", -2.25}, {"MR", 0.0}};
  const std::string r = Report(s);
  EXPECT_TRUE(Has(r, "with_map_uncertainty                  0.158    0.360    0.033    6787\n"))
      << r;
  EXPECT_TRUE(Has(r, "without_map_uncertainty                   -\n")) << r;
  EXPECT_TRUE(Has(r, "offline_with_map_uncertainty              -\n")) << r;
  EXPECT_TRUE(Has(r, "with vs without (offline)             -1.5%    -2.2%     0.0%\n")) << r;
}

}  // namespace
}  // namespace mapunc::run
