// The generated dataroot follows the nuScenes v1.0 schema: 13 tables, every
// token reference resolves, prev/next chains are consistent and move forward
// in time, six keyframe cameras per sample, images decode at the stated size,
// and the map expansion's references resolve.
#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <set>

#include "tests/synth/test_drive.hpp"

namespace mapunc::synth {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

class SynthSchema : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = new fs::path(testing::ScratchDir("schema"));
    SynthOptions o;
    o.out_dir = root_->string();
    o.seed = 9;
    o.scenes = 3;
    o.duration_s = 2.0;
    GenerateDrive(o);
    tables_ = new std::map<std::string, std::map<std::string, json>>();
    for (const char* t :
         {"attribute", "calibrated_sensor", "category", "ego_pose", "instance", "log", "map",
          "sample", "sample_annotation", "sample_data", "scene", "sensor", "visibility"}) {
      const json rows = testing::LoadJson(*root_ / "v1.0-synth" / (std::string(t) + ".json"));
      auto& m = (*tables_)[t];
      for (const auto& r : rows) {
        EXPECT_TRUE(m.emplace(r.at("token").get<std::string>(), r).second)
            << "duplicate token in " << t;
      }
    }
  }
  static void TearDownTestSuite() {
    fs::remove_all(*root_);
    delete root_;
    delete tables_;
  }
  static const std::map<std::string, json>& T(const std::string& name) { return tables_->at(name); }
  static bool Has(const std::string& table, const json& token) {
    return token.is_string() && T(table).count(token.get<std::string>()) > 0;
  }

  static fs::path* root_;
  static std::map<std::string, std::map<std::string, json>>* tables_;
};
fs::path* SynthSchema::root_ = nullptr;
std::map<std::string, std::map<std::string, json>>* SynthSchema::tables_ = nullptr;

TEST_F(SynthSchema, ForeignKeysResolve) {
  const std::vector<std::tuple<std::string, std::string, std::string>> keys = {
      {"calibrated_sensor", "sensor_token", "sensor"},
      {"instance", "category_token", "category"},
      {"instance", "first_annotation_token", "sample_annotation"},
      {"instance", "last_annotation_token", "sample_annotation"},
      {"sample", "scene_token", "scene"},
      {"sample_annotation", "sample_token", "sample"},
      {"sample_annotation", "instance_token", "instance"},
      {"sample_annotation", "visibility_token", "visibility"},
      {"sample_data", "sample_token", "sample"},
      {"sample_data", "ego_pose_token", "ego_pose"},
      {"sample_data", "calibrated_sensor_token", "calibrated_sensor"},
      {"scene", "log_token", "log"},
      {"scene", "first_sample_token", "sample"},
      {"scene", "last_sample_token", "sample"}};
  for (const auto& [table, field, target] : keys)
    for (const auto& [tok, r] : T(table))
      EXPECT_TRUE(Has(target, r.at(field))) << table << "." << field << " of " << tok;
  for (const auto& [tok, r] : T("sample_annotation"))
    for (const auto& a : r.at("attribute_tokens")) EXPECT_TRUE(Has("attribute", a));
  for (const auto& [tok, r] : T("map"))
    for (const auto& l : r.at("log_tokens")) EXPECT_TRUE(Has("log", l));
  EXPECT_EQ(T("scene").size(), 3u);
  EXPECT_EQ(T("sensor").size(), 6u);
}

TEST_F(SynthSchema, ChainsAreSymmetricAndIncreaseInTime) {
  for (const char* table : {"sample", "sample_data", "sample_annotation"}) {
    for (const auto& [tok, r] : T(table)) {
      const std::string next = r.at("next"), prev = r.at("prev");
      if (!next.empty()) {
        ASSERT_TRUE(T(table).count(next)) << table << " " << tok;
        EXPECT_EQ(T(table).at(next).at("prev"), tok);
      }
      if (!prev.empty()) {
        ASSERT_TRUE(T(table).count(prev)) << table << " " << tok;
        EXPECT_EQ(T(table).at(prev).at("next"), tok);
      }
      if (!next.empty() && std::string(table) != "sample_annotation") {
        EXPECT_LT(r.at("timestamp").get<int64_t>(),
                  T(table).at(next).at("timestamp").get<int64_t>());
      }
      if (!next.empty() && std::string(table) == "sample_annotation") {
        const auto& s0 = T("sample").at(r.at("sample_token"));
        const auto& s1 = T("sample").at(T(table).at(next).at("sample_token"));
        EXPECT_LT(s0.at("timestamp").get<int64_t>(), s1.at("timestamp").get<int64_t>());
        EXPECT_EQ(r.at("instance_token"), T(table).at(next).at("instance_token"));
      }
    }
  }
  // Scene -> samples: nbr_samples links from first to last, all at 2 Hz.
  for (const auto& [tok, sc] : T("scene")) {
    std::string cur = sc.at("first_sample_token");
    int n = 0;
    int64_t last_ts = 0;
    while (!cur.empty()) {
      const auto& s = T("sample").at(cur);
      EXPECT_EQ(s.at("scene_token"), tok);
      if (n > 0) {
        EXPECT_EQ(s.at("timestamp").get<int64_t>() - last_ts, 500000);
      }
      last_ts = s.at("timestamp");
      ++n;
      if (s.at("next") == "") {
        EXPECT_EQ(cur, sc.at("last_sample_token").get<std::string>());
      }
      cur = s.at("next");
    }
    EXPECT_EQ(n, sc.at("nbr_samples").get<int>());
  }
  // Instance chains count their annotations.
  for (const auto& [tok, inst] : T("instance")) {
    std::string cur = inst.at("first_annotation_token");
    int n = 0;
    while (!cur.empty()) ++n, cur = T("sample_annotation").at(cur).at("next");
    EXPECT_EQ(n, inst.at("nbr_annotations").get<int>());
  }
}

TEST_F(SynthSchema, SixKeyframeCamerasPerSampleAndSweepChainsStayOnTheirSensor) {
  std::map<std::string, std::set<std::string>> key_channels;
  for (const auto& [tok, sd] : T("sample_data")) {
    const auto& cs = T("calibrated_sensor").at(sd.at("calibrated_sensor_token"));
    const std::string ch = T("sensor").at(cs.at("sensor_token")).at("channel");
    const auto& smp = T("sample").at(sd.at("sample_token"));
    const int64_t dt = sd.at("timestamp").get<int64_t>() - smp.at("timestamp").get<int64_t>();
    if (sd.at("is_key_frame").get<bool>()) {
      EXPECT_TRUE(key_channels[sd.at("sample_token")].insert(ch).second)
          << "two keyframes of " << ch;
      EXPECT_GE(dt, 0);
      EXPECT_LE(dt, 50000);  // cameras of a keyframe exposed within 50 ms
      EXPECT_EQ(sd.at("filename").get<std::string>().rfind("samples/" + ch + "/", 0), 0u);
    } else {
      EXPECT_LT(dt, 0);  // a sweep belongs to the next keyframe
      EXPECT_EQ(sd.at("filename").get<std::string>().rfind("sweeps/" + ch + "/", 0), 0u);
    }
    // One ego pose per sample_data, at its timestamp.
    EXPECT_EQ(T("ego_pose").at(sd.at("ego_pose_token")).at("timestamp"), sd.at("timestamp"));
    const std::string next = sd.at("next");
    if (!next.empty()) {
      EXPECT_EQ(T("calibrated_sensor")
                    .at(T("sample_data").at(next).at("calibrated_sensor_token"))
                    .at("sensor_token"),
                cs.at("sensor_token"));
      const int64_t gap = T("sample_data").at(next).at("timestamp").get<int64_t>() -
                          sd.at("timestamp").get<int64_t>();
      EXPECT_NEAR(gap, 83333, 2);  // 12 Hz
    }
  }
  for (const auto& [tok, s] : T("sample")) EXPECT_EQ(key_channels[tok].size(), 6u) << tok;
}

TEST_F(SynthSchema, EveryImageExistsAndDecodesAtItsStatedSize) {
  int n = 0;
  for (const auto& [tok, sd] : T("sample_data")) {
    const fs::path p = *root_ / sd.at("filename").get<std::string>();
    ASSERT_TRUE(fs::exists(p)) << p;
    const cv::Mat img = cv::imread(p.string(), cv::IMREAD_COLOR);
    ASSERT_FALSE(img.empty()) << p;
    EXPECT_EQ(img.cols, sd.at("width").get<int>());
    EXPECT_EQ(img.rows, sd.at("height").get<int>());
    ++n;
  }
  EXPECT_EQ(n, 3 * 6 * (3 * 6 + 1));  // 3 scenes, 6 cameras, 4 samples -> 19 frames each
}

TEST_F(SynthSchema, ScenesNameTheirConditionAndTruthFilesCoverAnnotatedAgents) {
  std::set<std::string> conds;
  for (const auto& [tok, sc] : T("scene")) {
    const std::string d = sc.at("description");
    conds.insert(d.substr(0, d.find(',')));
    const json truth =
        testing::LoadJson(*root_ / "mapunc_truth" / (sc.at("name").get<std::string>() + ".json"));
    EXPECT_EQ(truth.at("scene_token"), tok);
    EXPECT_EQ(truth.at("rate_hz"), 10);
    const size_t n = truth.at("timestamps_us").size();
    EXPECT_EQ(truth.at("ego").at("x").size(), n);
    std::set<std::string> with_truth;
    for (const auto& a : truth.at("agents")) {
      if (a.at("instance_token") != "") with_truth.insert(a.at("instance_token"));
      EXPECT_LE(a.at("first_index").get<size_t>() + a.at("x").size(), n);
    }
    for (const auto& [itok, inst] : T("instance")) {
      const auto& first = T("sample_annotation").at(inst.at("first_annotation_token"));
      if (T("sample").at(first.at("sample_token")).at("scene_token") == tok) {
        EXPECT_TRUE(with_truth.count(itok));
      }
    }
  }
  EXPECT_EQ(conds, (std::set<std::string>{"day", "night", "rain"}));
}

TEST_F(SynthSchema, MapExpansionReferencesResolve) {
  const json m = testing::LoadJson(*root_ / "maps" / "expansion" / "synth-city.json");
  std::map<std::string, std::set<std::string>> ix;
  for (const char* layer :
       {"polygon", "line", "node", "drivable_area", "road_segment", "road_block", "lane",
        "ped_crossing", "walkway", "stop_line", "carpark_area", "road_divider", "lane_divider",
        "traffic_light", "lane_connector"}) {
    ASSERT_TRUE(m.contains(layer)) << layer;
    for (const auto& r : m.at(layer)) ix[layer].insert(r.at("token").get<std::string>());
  }
  for (const auto& p : m.at("polygon")) {
    EXPECT_GE(p.at("exterior_node_tokens").size(), 3u);
    for (const auto& n : p.at("exterior_node_tokens")) EXPECT_TRUE(ix["node"].count(n));
  }
  for (const auto& l : m.at("line")) {
    EXPECT_GE(l.at("node_tokens").size(), 2u);
    for (const auto& n : l.at("node_tokens")) EXPECT_TRUE(ix["node"].count(n));
  }
  for (const char* layer :
       {"road_segment", "lane", "ped_crossing", "walkway", "stop_line", "lane_connector"})
    for (const auto& r : m.at(layer))
      EXPECT_TRUE(ix["polygon"].count(r.at("polygon_token"))) << layer;
  for (const char* layer : {"road_divider", "lane_divider"})
    for (const auto& r : m.at(layer)) EXPECT_TRUE(ix["line"].count(r.at("line_token"))) << layer;
  for (const auto& r : m.at("lane"))
    for (const char* side : {"left_lane_divider_segments", "right_lane_divider_segments"})
      for (const auto& s : r.at(side)) EXPECT_TRUE(ix["node"].count(s.at("node_token")));
  EXPECT_GT(m.at("lane").size(), 0u);
  EXPECT_GT(m.at("ped_crossing").size(), 0u);
  EXPECT_GT(m.at("lane_divider").size() + m.at("road_divider").size(), 0u);
  // Every lane and connector has a centreline and connectivity.
  for (const char* layer : {"lane", "lane_connector"})
    for (const auto& r : m.at(layer)) {
      const std::string t = r.at("token");
      EXPECT_TRUE(m.at("arcline_path_3").contains(t));
      ASSERT_TRUE(m.at("connectivity").contains(t));
      for (const auto& o : m.at("connectivity").at(t).at("outgoing"))
        EXPECT_TRUE(ix["lane"].count(o) || ix["lane_connector"].count(o));
    }
  // The map record's basemap exists and is a PNG.
  for (const auto& [tok, r] : T("map")) {
    const std::string png = testing::ReadBytes(*root_ / r.at("filename").get<std::string>());
    ASSERT_GT(png.size(), 8u);
    EXPECT_EQ(png.substr(1, 3), "PNG");
  }
}

}  // namespace
}  // namespace mapunc::synth
