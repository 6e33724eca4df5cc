// `mapunc eval map`, `mapunc eval prediction` and `mapunc viz map` end to end: the hand-made
// fixture drive of tests/drive, maps made from its own ground truth written as a recording,
// the command run as a user would, its JSON read back.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <sstream>
#include <string>

#include "dds/bag_io.hpp"
#include "drive/ground_truth_map.hpp"
#include "drive/map_expansion.hpp"
#include "drive/nuscenes_drive.hpp"
#include "drive/track_resampler.hpp"
#include "recording/bag.hpp"
#include "tests/common/scratch_dir.hpp"
#include "tests/drive/nuscenes_fixture.hpp"
#include "viz/figure_frame.hpp"

namespace mapunc {
namespace {

namespace fs = std::filesystem;

class EvalCommand : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = testing::FreshScratchDir("eval-cmd");
    root_ = (dir_ / "drive").string();
    testing::WriteNuScenesFixture(root_);
  }

  // One map per 10 Hz tick of the scene: the ground truth itself, with scale b, every vertex
  // of `shift_class` moved sideways by `shift_m`.
  std::string WriteMaps(const std::string& name, double b, int shift_class, double shift_m) {
    const auto drive = drive::NuScenesDrive::Load(root_, "v1.0-fixture");
    const auto& scene = drive.scenes().at(0);
    const auto expansion = drive::MapExpansion::Load(drive.MapExpansionPath(scene.location));
    const std::string path = (dir_ / name).string();
    BagWriter bag(path);
    dds::AddRegisteredTopic(bag, dds::kMapTopic);
    drive::TrackResampler resampler(scene);
    for (int64_t t : resampler.TickStamps()) {
      // As many vertices as the evaluation extracts (100), so the maps are the ground truth
      // itself rather than a 20-vertex approximation of it.
      drive::GtOptions options;
      options.num_vertices = 100;
      VectorMap map =
          drive::ExtractGroundTruthMap(expansion, scene.EgoPoseAt(t).Planar(), t, options);
      for (auto& e : map.elements) {
        e.score = 0.9;
        for (auto& v : e.vertices) {
          v.b_x = v.b_y = b;
          if (static_cast<int>(e.Label()) == shift_class) v.y += shift_m;
        }
      }
      map.producer = "test";
      const dds::Status st = dds::WriteMap(bag, map, t);
      EXPECT_TRUE(st.ok()) << st.error();
      ++maps_written_;
    }
    bag.Flush();
    return path;
  }

  nlohmann::json Run(const std::string& args, int* rc = nullptr) {
    const std::string json = (dir_ / "out.json").string();
    fs::remove(json);
    const std::string cmd = std::string(MAPUNC_BIN_DIR) + "/mapunc " + args + " --json " + json +
                            " > " + (dir_ / "log.txt").string() + " 2>&1";
    const int status = std::system(cmd.c_str());
    if (rc) *rc = status;
    EXPECT_EQ(status, 0) << cmd;
    std::ifstream in(json);
    if (!in) return {};
    return nlohmann::json::parse(in);
  }

  fs::path dir_;
  std::string root_;
  int maps_written_ = 0;
};

TEST_F(EvalCommand, GroundTruthAsPredictionScoresMapOneAndReportsEveryContractKey) {
  const std::string maps = WriteMaps("gt.db3", 0.2, -1, 0.0);
  const nlohmann::json j = Run("eval map --drive " + root_ + " --maps " + maps);
  ASSERT_FALSE(j.is_null());
  EXPECT_EQ(j["maps_scored"].get<int>(), maps_written_);
  EXPECT_DOUBLE_EQ(j["mAP"].get<double>(), 1.0);
  for (const char* c : {"divider", "ped_crossing", "boundary"})
    EXPECT_DOUBLE_EQ(j["AP"][c].get<double>(), 1.0) << c;
  // The fixture's scene description says "Night".
  EXPECT_DOUBLE_EQ(j["by_condition"]["night"]["mAP"].get<double>(), 1.0);
  EXPECT_NEAR(j["b_by_condition"]["night"].get<double>(), 0.2, 1e-6);
  // Means exactly on the truth: every coordinate inside both intervals.
  EXPECT_NEAR(j["calibration"]["coverage_50"].get<double>(), 1.0, 1e-9);
  EXPECT_NEAR(j["calibration"]["coverage_90"].get<double>(), 1.0, 1e-9);
  EXPECT_TRUE(j["calibration"]["nll"].is_number());
  for (const char* band : {"0-10", "10-20", "20-30"})
    EXPECT_TRUE(j["b_by_distance"].contains(band));
  EXPECT_TRUE(j["b_by_class"].contains("boundary"));
}

TEST_F(EvalCommand, DividersShiftedBySevenTenthsFailOnlyTheTightestThreshold) {
  const std::string maps = WriteMaps("shifted.db3", 0.2, static_cast<int>(MapClass::kDivider), 0.7);
  const nlohmann::json j = Run("eval map --drive " + root_ + " --maps " + maps);
  ASSERT_FALSE(j.is_null());
  EXPECT_DOUBLE_EQ(j["AP_by_threshold"]["divider"]["0.5"].get<double>(), 0.0);
  EXPECT_DOUBLE_EQ(j["AP_by_threshold"]["divider"]["1.0"].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(j["AP_by_threshold"]["divider"]["1.5"].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(j["AP"]["boundary"].get<double>(), 1.0);
  // The shifted dividers' y errors are 0.7 m against b = 0.2: outside ln 10 * 0.2 = 0.46 m.
  EXPECT_LT(j["calibration_by_class"]["divider"]["y"]["coverage_90"].get<double>(), 0.1);
  EXPECT_NEAR(j["calibration_by_class"]["divider"]["x"]["coverage_90"].get<double>(), 1.0, 1e-9);
}

TEST_F(EvalCommand, VerticesCsvHoldsEveryCalibratedVertexWithItsError) {
  // The shifted dividers again: each of their rows is 0.7 m off in y, the boundaries' on the
  // truth.
  const std::string maps = WriteMaps("shifted.db3", 0.2, static_cast<int>(MapClass::kDivider), 0.7);
  const std::string csv = (dir_ / "vertices.csv").string();
  const nlohmann::json j =
      Run("eval map --drive " + root_ + " --maps " + maps + " --vertices-csv " + csv);
  ASSERT_FALSE(j.is_null());
  std::ifstream in(csv);
  std::string line;
  ASSERT_TRUE(std::getline(in, line));
  EXPECT_EQ(line, "stamp_ns,class,condition,index,count,truth_x,truth_y,mu_x,mu_y,b_x,b_y");
  int64_t rows = 0, dividers = 0;
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string x; std::getline(ss, x, ',');) f.push_back(x);
    ASSERT_EQ(f.size(), 11u) << line;
    ++rows;
    EXPECT_EQ(f[2], "night");
    const double dy = std::stod(f[6]) - std::stod(f[8]);
    if (f[1] == "divider") {
      ++dividers;
      EXPECT_NEAR(std::abs(dy), 0.7, 1e-3) << line;
    } else if (f[1] == "boundary") {
      EXPECT_NEAR(dy, 0.0, 1e-3) << line;
    } else {  // a ring's correspondence is not exact, but far from the dividers' 0.7 m
      EXPECT_LT(std::abs(dy), 0.2) << line;
    }
    EXPECT_NEAR(std::stod(f[10]), 0.2, 1e-6);
  }
  EXPECT_GT(dividers, 0);
  // One row per vertex the calibration counted (two coordinates each).
  EXPECT_EQ(2 * rows, j["calibration"]["count"].get<int64_t>());
}

TEST_F(EvalCommand, MissingRecordingFailsWithItsName) {
  int rc = 0;
  const std::string cmd = std::string(MAPUNC_BIN_DIR) + "/mapunc eval map --drive " + root_ +
                          " --maps " + (dir_ / "nope.db3").string() + " > " +
                          (dir_ / "log.txt").string() + " 2>&1";
  rc = std::system(cmd.c_str());
  EXPECT_NE(rc, 0);
  std::ifstream log(dir_ / "log.txt");
  const std::string text((std::istreambuf_iterator<char>(log)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("nope.db3"), std::string::npos) << text;
}

TEST_F(EvalCommand, VizWritesOneFigurePerRequestedFrame) {
  const std::string maps = WriteMaps("gt.db3", 0.3, -1, 0.0);
  const std::string out = (dir_ / "fig").string();
  const std::string cmd = std::string(MAPUNC_BIN_DIR) + "/mapunc viz map --drive " + root_ +
                          " --maps " + maps + " --out " + out + " --frames 2 --cameras > " +
                          (dir_ / "log.txt").string() + " 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  int pngs = 0;
  for (const auto& e : fs::directory_iterator(out)) pngs += e.path().extension() == ".png";
  EXPECT_EQ(pngs, 2);
}

TEST_F(EvalCommand, WithoutMapExpansionEvalStopsNamingTheLocationAndWritesNothing) {
  const std::string maps = WriteMaps("gt.db3", 0.2, -1, 0.0);
  fs::remove(fs::path(root_) / "maps" / "expansion" / "test-town.json");
  const fs::path json = dir_ / "none.json", frames = dir_ / "none.jsonl", csv = dir_ / "none.csv";
  const std::string log = (dir_ / "none.log").string();
  const std::string cmd = std::string(MAPUNC_BIN_DIR) + "/mapunc eval map --drive " + root_ +
                          " --maps " + maps + " --json " + json.string() + " --frames-jsonl " +
                          frames.string() + " --vertices-csv " + csv.string() + " > " + log +
                          " 2>&1";
  EXPECT_NE(std::system(cmd.c_str()), 0) << cmd;
  std::ifstream in(log);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("no map expansion for location test-town: nothing to score"),
            std::string::npos)
      << text;
  EXPECT_FALSE(fs::exists(json));
  EXPECT_FALSE(fs::exists(frames));
  EXPECT_FALSE(fs::exists(csv));
}

TEST_F(EvalCommand, WithoutMapExpansionVizDrawsThePredictionAndCamerasWithoutATruthPanel) {
  const std::string maps = WriteMaps("gt.db3", 0.3, -1, 0.0);
  auto figure = [&](const std::string& name) {
    const std::string out = (dir_ / name).string();
    const std::string cmd = std::string(MAPUNC_BIN_DIR) + "/mapunc viz map --drive " + root_ +
                            " --maps " + maps + " --out " + out + " --frames 1 --cameras > " +
                            (dir_ / (name + ".log")).string() + " 2>&1";
    EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
    cv::Mat img;
    for (const auto& e : fs::directory_iterator(out))
      if (e.path().extension() == ".png") img = cv::imread(e.path().string());
    return img;
  };
  const cv::Mat with_truth = figure("with");
  fs::remove(fs::path(root_) / "maps" / "expansion" / "test-town.json");
  const cv::Mat without = figure("without");
  ASSERT_FALSE(with_truth.empty());
  ASSERT_FALSE(without.empty());
  // One framed BEV panel fewer (30 m at the default 12 px/m with its axes and legend; a
  // separator at most besides).
  const int panel =
      viz::FramePanel(viz::BevCanvas(viz::BevView{60.0, 30.0, 12.0}), "t", viz::MapClassLegend())
          .cols;
  EXPECT_EQ(without.rows, with_truth.rows);
  EXPECT_LE(without.cols, with_truth.cols - panel);
  EXPECT_GE(without.cols, with_truth.cols - panel - 16);
}

TEST_F(EvalCommand, PredictionsNeedFullHistoryAndFuture) {
  // The fixture scene lasts 2 s: no window of 2 s history + 3 s future fits, so every
  // prediction is counted as not eligible and nothing is scored.
  const auto drive = drive::NuScenesDrive::Load(root_, "v1.0-fixture");
  const auto& scene = drive.scenes().at(0);
  const std::string path = (dir_ / "pred.db3").string();
  {
    BagWriter bag(path);
    dds::AddRegisteredTopic(bag, dds::kPredictionsTopic);
    drive::TrackResampler resampler(scene);
    const int64_t t0 = resampler.TickStamps().at(10);
    PredictionSet set;
    set.stamp_ns = t0;
    set.tracks_stamp_ns = t0;
    for (uint32_t id : {1u, 0xFFFFFFFFu}) {
      AgentPrediction a;
      a.agent_id = id;
      a.cls = AgentClass::kVehicle;
      TrajectoryMode m;
      m.probability = 1.0;
      for (int k = 1; k <= 30; ++k) m.steps.push_back({1.0 * k, 0.0, 0.1, 0.1});
      a.modes.push_back(m);
      set.agents.push_back(a);
    }
    const dds::Status st = dds::WritePredictions(bag, set, true, t0);
    ASSERT_TRUE(st.ok()) << st.error();
  }
  const nlohmann::json j = Run("eval prediction --drive " + root_ + " --predictions " + path);
  ASSERT_FALSE(j.is_null());
  EXPECT_EQ(j["messages"].get<int>(), 1);
  EXPECT_EQ(j["agents_not_eligible"].get<int>(), 2);
  EXPECT_EQ(j["count"].get<int>(), 0);
  EXPECT_EQ(j["ego"]["count"].get<int>(), 0);
  EXPECT_TRUE(j["minADE"].is_null());
  EXPECT_TRUE(j.contains("by_class"));
}

// On a generated drive with real motion (or MAPUNC_EVAL_DRIVE=<dataroot>): predictions that
// are the truth itself score 0 for every eligible agent and the ego, and a constant-velocity
// guess scores worse.
TEST(EvalCommandOnDrive, TruthScoresZeroAndConstantVelocityDoesNot) {
  const fs::path dir =
      fs::temp_directory_path() / ("mapunc-eval-drive-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::string root_dir;
  if (const char* env = std::getenv("MAPUNC_EVAL_DRIVE")) {
    root_dir = env;
  } else {  // 8 s: agents with 2 s of history and 3 s of future; no images needed
    root_dir = (dir / "drive").string();
    const std::string cmd = std::string(MAPUNC_BIN_DIR) + "/mapunc synth --out " + root_dir +
                            " --seed 4 --scenes 1 --duration-s 8 --no-images > " +
                            (dir / "synth.log").string() + " 2>&1";
    ASSERT_EQ(std::system(cmd.c_str()), 0) << "see " << (dir / "synth.log").string();
  }
  const char* root = root_dir.c_str();
  std::string version;
  for (const auto& e : fs::directory_iterator(root))
    if (fs::exists(e.path() / "scene.json")) version = e.path().filename().string();
  const auto drive = drive::NuScenesDrive::Load(root, version);
  const int64_t step = 100'000'000;
  auto write = [&](const std::string& name, bool perfect) -> std::string {
    const std::string path = (dir / name).string();
    BagWriter bag(path);
    dds::AddRegisteredTopic(bag, dds::kPredictionsTopic);
    for (const auto& scene : drive.scenes()) {
      drive::TrackResampler r(scene);
      for (int64_t t0 : r.TickStamps()) {
        PredictionSet set;
        set.stamp_ns = set.tracks_stamp_ns = t0;
        auto add = [&](uint32_t id, AgentClass cls, const std::function<Eigen::Vector2d(int)>& at,
                       Eigen::Vector2d p0, Eigen::Vector2d v0) {
          AgentPrediction a{id, cls, {}};
          TrajectoryMode m;
          m.probability = 1.0;
          for (int k = 1; k <= 30; ++k) {
            const Eigen::Vector2d p = perfect ? at(k) : Eigen::Vector2d(p0 + v0 * 0.1 * k);
            m.steps.push_back({p.x(), p.y(), 0.1, 0.1});
          }
          a.modes.push_back(m);
          set.agents.push_back(a);
        };
        const EgoState ego = r.EgoAt(t0);
        add(0xFFFFFFFFu, AgentClass::kVehicle,
            [&](int k) {
              return Eigen::Vector2d(r.EgoAt(t0 + k * step).pose.translation.head<2>());
            },
            ego.pose.translation.head<2>(), {ego.vx_mps, ego.vy_mps});
        for (const auto& a : r.TracksAt(t0).agents) {
          add(a.id, a.cls,
              [&](int k) {
                for (const auto& b : r.TracksAt(t0 + k * step).agents)
                  if (b.id == a.id) return Eigen::Vector2d(b.x_m, b.y_m);
                return Eigen::Vector2d(a.x_m, a.y_m);
              },
              {a.x_m, a.y_m}, {a.vx_mps, a.vy_mps});
        }
        const dds::Status st = dds::WritePredictions(bag, set, true, t0);
        EXPECT_TRUE(st.ok()) << st.error();
      }
    }
    return path;
  };
  auto run = [&](const std::string& pred) {
    const std::string json = (dir / "out.json").string();
    const std::string cmd = std::string(MAPUNC_BIN_DIR) + "/mapunc eval prediction --drive " +
                            root + " --predictions " + pred + " --json " + json +
                            " > /dev/null 2>&1";
    EXPECT_EQ(std::system(cmd.c_str()), 0);
    std::ifstream in(json);
    return nlohmann::json::parse(in);
  };
  const nlohmann::json perfect = run(write("truth.db3", true));
  const nlohmann::json cv = run(write("cv.db3", false));
  ASSERT_GT(perfect["count"].get<int>(), 0);
  ASSERT_GT(perfect["ego"]["count"].get<int>(), 0);
  EXPECT_NEAR(perfect["minADE"].get<double>(), 0.0, 1e-3);
  EXPECT_NEAR(perfect["ego"]["minFDE"].get<double>(), 0.0, 1e-3);
  EXPECT_DOUBLE_EQ(perfect["MR"].get<double>(), 0.0);
  EXPECT_EQ(cv["count"].get<int>(), perfect["count"].get<int>());
  EXPECT_GT(cv["minFDE"].get<double>(), 0.1);
  std::printf(
      "count %d (ego %d); constant velocity: minADE %.3f minFDE %.3f MR %.3f, ego minFDE %.3f\n",
      cv["count"].get<int>(), cv["ego"]["count"].get<int>(), cv["minADE"].get<double>(),
      cv["minFDE"].get<double>(), cv["MR"].get<double>(), cv["ego"]["minFDE"].get<double>());
  fs::remove_all(dir);
}

TEST_F(EvalCommand, ADiagnosticsFileCutShortIsAnErrorNotAQuietPart) {
  const std::string maps = WriteMaps("full.db3", 0.2, static_cast<int>(MapClass::kDivider), 0.7);
  const std::string log = (dir_ / "full.log").string();
  const std::string cmd = std::string(MAPUNC_BIN_DIR) + "/mapunc eval map --drive " + root_ +
                          " --maps " + maps + " --vertices-csv /dev/full > " + log + " 2>&1";
  EXPECT_NE(std::system(cmd.c_str()), 0) << cmd;
  std::ifstream in(log);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("failed writing '/dev/full'"), std::string::npos) << text;
}

}  // namespace
}  // namespace mapunc
