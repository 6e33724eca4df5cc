// soak.json, soak.csv and the plots from a made-up record: every key the
// issue names, lost split by the fault windows, rates over minute windows,
// detection and recovery per fault, and `ok` failing for each reason.
#include "run/soak_report.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "run/soak_plots.hpp"
#include "tests/common/scratch_dir.hpp"

namespace mapunc::run {
namespace {

using nlohmann::json;

// 180 s: the map at 10 Hz (4 lost at 44 s inside the kill's window, 1 at 150 s
// outside any), a camera at 12 Hz in the first two minutes and 6 Hz in the
// third, predictions at 10 Hz map-based except while the mapper is down
// (40..43 s), health DEGRADED at 41 s, RSS growing 1 MB/min.
SoakRecord Record() {
  SoakRecord r;
  r.duration_s = 180;
  r.topics["mapunc/map"].reliable = true;
  r.topics["mapunc/camera/CAM_FRONT/image"].reliable = false;
  for (int i = 0; i < 1800; ++i) {
    const double t = i * 0.1;
    r.topics["mapunc/map"].events.push_back({t, 0, false});
    r.predictions.push_back({t, !(t >= 40 && t < 43.25)});
    r.latency.push_back({t, 20.0 + (i % 100 == 0 ? 30.0 : 0.0)});
  }
  r.topics["mapunc/map"].events[440].lost = 4;   // 44 s: inside the kill's window
  r.topics["mapunc/map"].events[1500].lost = 1;  // 150 s: outside every fault
  for (double t = 0; t < 180; t += t < 120 ? 1.0 / 12 : 1.0 / 6)
    r.topics["mapunc/camera/CAM_FRONT/image"].events.push_back({t, 3, t > 170});
  r.faults = {{"kill", "mapper", 40.0, 43.0}, {"drop_camera", "CAM_FRONT", 100.0, 110.0}};
  r.health = {{39, "mapunc-predictor", HealthLevel::kOk},
              {41, "mapunc-predictor", HealthLevel::kDegraded},
              {44, "mapunc-predictor", HealthLevel::kOk}};
  for (int t = 1; t < 180; ++t)
    r.processes["mapper"].push_back({double(t), 0, 100.0 + t / 60.0, t % 2 ? 30.0 : 50.0, 12, 40});
  r.restarts = {{"bridge", 0}, {"mapper", 1}, {"predictor", 0}};
  return r;
}

TEST(SoakReport, HasExactlyTheIssuesKeys) {
  const json j = BuildSoakJson(Record());
  std::vector<std::string> keys;
  for (const auto& [k, v] : j.items()) keys.push_back(k);
  EXPECT_EQ(keys, (std::vector<std::string>{"cpu_pct", "crashes", "duration_s", "faults",
                                            "latency_ms", "lost", "lost_in_faults", "ok", "rate_hz",
                                            "restarts", "rss_growth_mb_per_h", "rss_mb"}));
  for (const char* s : {"bridge", "mapper", "predictor"}) {
    EXPECT_TRUE(j["restarts"].contains(s)) << s;
    EXPECT_TRUE(j["rss_mb"][s].contains("start") && j["rss_mb"][s].contains("end") &&
                j["rss_mb"][s].contains("max"))
        << s;
    EXPECT_TRUE(j["rss_growth_mb_per_h"].contains(s)) << s;
    EXPECT_TRUE(j["cpu_pct"][s].contains("p50")) << s;
  }
  for (const auto& f : j["faults"])
    for (const char* k : {"kind", "target", "at_s", "ends_s", "detected_s", "recovered_s"})
      EXPECT_TRUE(f.contains(k)) << k;
  EXPECT_TRUE(j["latency_ms"]["end_to_end"].contains("p99"));
  EXPECT_TRUE(j["rss_mb"]["bridge"]["start"].is_null());  // never sampled
}

TEST(SoakReport, LostIsSplitByTheFaultWindowsAndOnlyForReliableTopics) {
  SoakRecord r = Record();
  json j = BuildSoakJson(r);
  // 44 s lies in the kill's window (40 s .. 43 s + 2 s allowance).
  EXPECT_EQ(j["lost_in_faults"]["mapunc/map"], 4);
  EXPECT_EQ(j["lost"]["mapunc/map"], 1);
  EXPECT_FALSE(j["lost"].contains("mapunc/camera/CAM_FRONT/image"));  // best effort
  EXPECT_FALSE(j["ok"].get<bool>());
  r.topics["mapunc/map"].events[1500].lost = 0;
  j = BuildSoakJson(r);
  EXPECT_EQ(j["lost"]["mapunc/map"], 0);
  EXPECT_TRUE(j["ok"].get<bool>());
  r.topics["mapunc/map"].events[460].lost = 2;  // 46 s: just past the window
  EXPECT_FALSE(BuildSoakJson(r)["ok"].get<bool>());
}

TEST(SoakReport, RatesAreOverMinuteWindowsDetectionAndRecoveryPerFault) {
  const json j = BuildSoakJson(Record());
  EXPECT_NEAR(j["rate_hz"]["mapunc/map"]["p50"].get<double>(), 10.0, 1e-9);
  EXPECT_NEAR(j["rate_hz"]["mapunc/camera/CAM_FRONT/image"]["min"].get<double>(), 6.0, 0.05);
  EXPECT_NEAR(j["rate_hz"]["mapunc/camera/CAM_FRONT/image"]["p50"].get<double>(), 12.0, 0.05);
  const json& kill = j["faults"][0];
  EXPECT_EQ(kill["kind"], "kill");
  EXPECT_EQ(kill["target"], "mapper");
  EXPECT_DOUBLE_EQ(kill["detected_s"].get<double>(), 41.0);
  EXPECT_NEAR(kill["recovered_s"].get<double>(), 43.3, 1e-6);  // first map-based after 43 s
  const json& drop = j["faults"][1];
  EXPECT_TRUE(drop["detected_s"].is_null());  // nobody reported DEGRADED
  EXPECT_NEAR(drop["recovered_s"].get<double>(), 110.0, 1e-6);
  EXPECT_DOUBLE_EQ(j["latency_ms"]["end_to_end"]["p50"].get<double>(), 20.0);
  EXPECT_DOUBLE_EQ(j["latency_ms"]["end_to_end"]["max"].get<double>(), 50.0);
  EXPECT_NEAR(j["rss_growth_mb_per_h"]["mapper"].get<double>(), 60.0, 0.01);
  EXPECT_DOUBLE_EQ(j["rss_mb"]["mapper"]["start"].get<double>(), 100.017);
  EXPECT_DOUBLE_EQ(j["cpu_pct"]["mapper"]["p50"].get<double>(), 30.0);
  EXPECT_EQ(j["restarts"]["mapper"], 1);
}

TEST(SoakReport, DetectionCountsOnlyTheFaultsDependants) {
  using V = std::vector<std::string>;
  EXPECT_EQ(Dependants({"kill", "mapper", {}, {}}), V{"mapunc-predictor"});
  EXPECT_EQ(Dependants({"stop", "predictor", {}, {}}), V{});
  EXPECT_EQ(Dependants({"drop_camera", "CAM_BACK", {}, {}}), V{"mapunc-mapper"});
  EXPECT_EQ(Dependants({"corrupt", "tracks", {}, {}}), V{"mapunc-predictor"});
  EXPECT_EQ(Dependants({"clock_jump", "bridge", {}, {}}), (V{"mapunc-mapper", "mapunc-predictor"}));
  SoakRecord r = Record();
  // The mapper was DEGRADED too (for its own reasons): the kill's dependant is the predictor.
  r.health.insert(r.health.begin(), {40.5, "mapunc-mapper", HealthLevel::kDegraded});
  EXPECT_DOUBLE_EQ(*DetectedAt(r, r.faults[0]), 41.0);
  // The dropped camera: the mapper's report counts for it.
  r.health.push_back({101.0, "mapunc-predictor", HealthLevel::kDegraded});
  EXPECT_FALSE(DetectedAt(r, r.faults[1]));
  r.health.push_back({102.0, "mapunc-mapper", HealthLevel::kDegraded});
  EXPECT_DOUBLE_EQ(*DetectedAt(r, r.faults[1]), 102.0);
}

TEST(SoakReport, DescribesEachFaultsDetectionFirstMapAndRecovery) {
  SoakRecord r = Record();
  r.faults.push_back({"stop", "bridge", 170.0, {}});
  const std::string d = DescribeFaults(r);
  EXPECT_NE(d.find("kill mapper: at 40.00 s, ends 43.00 s, detected +1.00 s, first map +0.00 s, "
                   "first map-based prediction +0.30 s\n"),
            std::string::npos)
      << d;
  EXPECT_NE(d.find("stop bridge: not carried out to its end"), std::string::npos) << d;
}

TEST(SoakReport, NotOkForACrashASlowRecoveryOrAContractViolation) {
  SoakRecord r = Record();
  r.topics["mapunc/map"].events[1500].lost = 0;
  ASSERT_TRUE(BuildSoakJson(r)["ok"].get<bool>());
  SoakRecord crashed = r;
  crashed.crashes = 1;
  EXPECT_FALSE(BuildSoakJson(crashed)["ok"].get<bool>());
  SoakRecord slow = r;
  for (auto& p : slow.predictions) p.map_used = p.map_used && !(p.t_s >= 43 && p.t_s < 45.5);
  EXPECT_FALSE(BuildSoakJson(slow)["ok"].get<bool>());
  SoakRecord unfinished = r;
  unfinished.faults[1].ends_s.reset();  // interrupted during the fault
  EXPECT_FALSE(BuildSoakJson(unfinished)["ok"].get<bool>());
  SoakRecord broken = r;
  broken.violations["mapunc/predictions"] = 1;
  EXPECT_FALSE(BuildSoakJson(broken)["ok"].get<bool>());
}

TEST(SoakReport, TheCsvHasARowPerMinuteWithItsFaults) {
  const std::string csv = BuildSoakCsv(Record());
  std::istringstream is(csv);
  std::string header, line;
  std::getline(is, header);
  EXPECT_EQ(header.rfind("minute,start_s,end_s,faults,", 0), 0u) << header;
  EXPECT_NE(header.find("rate_hz.mapunc/map"), std::string::npos);
  EXPECT_NE(header.find("lost.mapunc/map"), std::string::npos);
  EXPECT_NE(header.find("rss_mb.mapper"), std::string::npos);
  std::vector<std::string> rows;
  while (std::getline(is, line)) rows.push_back(line);
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[0].rfind("0,0,60,\"kill:mapper\",", 0), 0u) << rows[0];
  EXPECT_EQ(rows[1].rfind("1,60,120,\"drop_camera:CAM_FRONT\",", 0), 0u) << rows[1];
  EXPECT_EQ(rows[2].rfind("2,120,180,\"\",", 0), 0u) << rows[2];
  // As many cells as columns in every row, also with a comma in a target.
  auto cells = [](const std::string& line) {
    size_t n = 1;
    bool quoted = false;
    for (char c : line) quoted ^= c == '"', n += c == ',' && !quoted;
    return n;
  };
  SoakRecord r = Record();
  r.faults[1].target = "images,tracks";
  r.duration_s = 180.4;  // a sliver of a minute at the end: no row
  std::istringstream again(BuildSoakCsv(r));
  std::getline(again, header);
  int n = 0;
  while (std::getline(again, line)) {
    EXPECT_EQ(cells(line), cells(header)) << line;
    ++n;
  }
  EXPECT_EQ(n, 3);
}

TEST(SoakPlots, WritesTheThreePngs) {
  const std::string dir = mapunc::testing::FreshScratchDir("soak-plots").string();
  const auto paths = DrawSoakPlots(Record(), dir);
  ASSERT_EQ(paths.size(), 3u);
  for (const char* name : {"rss.png", "latency.png", "rates.png"}) {
    const cv::Mat img = cv::imread(dir + "/" + name);
    EXPECT_FALSE(img.empty()) << name;
  }
}

}  // namespace
}  // namespace mapunc::run
