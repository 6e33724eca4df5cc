#include "run/run_html_report.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace mapunc::run {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

json Summary(const std::string& run_dir) {
  json s;
  s["drive"] = "data/<default>";
  s["version"] = "v1.0-mini";
  s["domain_id"] = 42;
  s["wall_s"] = 12.5;
  s["rates"]["mapunc/map"] = {{"nominal_hz", 10.0}, {"achieved_hz", 9.8}, {"messages", 98},
                              {"lost", 0},          {"late", 1},          {"dropped", 0}};
  s["latency_ms"]["end_to_end"] = {{"p50", 55.0}, {"p99", 90.0}, {"max", 120.0}};
  s["map"] = {{"mAP", 0.647}, {"calibration", {{"coverage_90", 0.88}}}};
  s["prediction"]["with_map_uncertainty"] = {
      {"minADE", 0.2}, {"minFDE", 0.4}, {"MR", 0.05}, {"count", 100}};
  s["figures"] = {{"map_gt_vs_online", run_dir + "/figures/map_gt_vs_online.png"},
                  {"animation", run_dir + "/figures/drive.avi"},
                  {"animation_frames", 3},
                  {"animation_frames_dir", run_dir + "/figures/animation"}};
  return s;
}

TEST(RenderHtmlReport, TablesFiguresAndTheFlipBookWithPathsRelativeToTheRun) {
  const std::string dir = ::testing::TempDir() + "/html_report_run";
  const std::string html = RenderHtmlReport(Summary(dir), dir);
  EXPECT_NE(html.find("<td>mapunc/map</td>"), std::string::npos);
  EXPECT_NE(html.find("<td>9.800</td>"), std::string::npos);
  EXPECT_NE(html.find("<td>0.647</td>"), std::string::npos);
  EXPECT_NE(html.find("<td>with_map_uncertainty</td>"), std::string::npos);
  // Relative, so the directory can be moved or served.
  EXPECT_NE(html.find("src=\"figures/map_gt_vs_online.png\""), std::string::npos) << html;
  EXPECT_EQ(html.find(dir + "/figures"), std::string::npos);
  EXPECT_NE(html.find("src=\"figures/animation/frame_0000.jpg\""), std::string::npos);
  EXPECT_NE(html.find("const n = 3"), std::string::npos);
  EXPECT_NE(html.find("href=\"figures/drive.avi\""), std::string::npos);
  // The drive's name is text, not markup.
  EXPECT_NE(html.find("data/&lt;default&gt;"), std::string::npos);
  EXPECT_EQ(html.find("data/<default>"), std::string::npos);
}

TEST(RenderHtmlReport, SaysWhatWasNotScoredInsteadOfEmptyTables) {
  json s;
  s["map_error"] = "no map expansion for location boston-seaport: nothing to score";
  const std::string html = RenderHtmlReport(s, "/tmp");
  EXPECT_NE(html.find("Not scored: no map expansion for location boston-seaport"),
            std::string::npos);
  EXPECT_EQ(html.find("<img"), std::string::npos);
}

TEST(WriteHtmlReport, WritesIndexHtmlAndNamesADirectoryItCannotWrite) {
  const std::string dir = ::testing::TempDir() + "/html_report_write";
  fs::create_directories(dir);
  EXPECT_EQ(WriteHtmlReport(Summary(dir), dir), dir + "/index.html");
  EXPECT_GT(fs::file_size(dir + "/index.html"), 500u);
  EXPECT_THROW(WriteHtmlReport(Summary(dir), dir + "/missing/sub"), std::runtime_error);
}

}  // namespace
}  // namespace mapunc::run
