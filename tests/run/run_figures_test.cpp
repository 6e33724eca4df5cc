// The run's figures (run/run_figures.hpp) on the hand-made fixture drive
// (tests/drive/nuscenes_fixture.hpp): which map the frame figures are drawn from.
#include "run/run_figures.hpp"

#include <gtest/gtest.h>

#include <filesystem>

#include "prediction/ego_agent.hpp"
#include "tests/common/scratch_dir.hpp"
#include "tests/drive/nuscenes_fixture.hpp"

namespace mapunc::run {
namespace {

namespace fs = std::filesystem;

MapElement Divider(double y) {
  MapElement e;
  e.class_probs[static_cast<int>(MapClass::kDivider)] = 1.0;
  e.score = 0.9;
  for (double x = -20.0; x <= 20.0; x += 5.0) e.vertices.push_back({x, y, 0.3, 0.3});
  return e;
}

// One mode straight ahead of the ego for 3 s.
PredictionSet EgoStraightOn(int64_t stamp, const Pose2& ego) {
  PredictionSet p;
  p.stamp_ns = p.map_stamp_ns = p.tracks_stamp_ns = stamp;
  AgentPrediction a;
  a.agent_id = prediction::kEgoTrackId;
  a.cls = AgentClass::kVehicle;
  TrajectoryMode m;
  m.probability = 1.0;
  for (int k = 1; k <= 30; ++k) {
    const Eigen::Vector2d g = ego.ToParent(Eigen::Vector2d(0.8 * k, 0.0));
    m.steps.push_back({g.x(), g.y(), 0.2, 0.2});
  }
  a.modes.push_back(m);
  p.agents.push_back(a);
  return p;
}

// Under load the predictor skips a map now and then. The frame figures show the
// map with the most elements in the middle half of the run, among the maps a
// prediction was made with: the one the predictor skipped has the most elements
// here, and the frame still has its prediction drawn.
TEST(RunFigures, TheFrameIsAMapAPredictionWasMadeWith) {
  const fs::path root = mapunc::testing::FreshScratchDir("run_figures");
  mapunc::testing::WriteNuScenesFixture(root.string());
  const mapunc::testing::FixtureTruth truth;
  FigureInputs in;
  in.dataroot = root.string();
  in.version = "v1.0-fixture";
  in.out_dir = (root / "figures").string();
  constexpr int kMaps = 20, kSkipped = 10;
  for (int k = 0; k < kMaps; ++k) {
    VectorMap m;
    m.stamp_ns = truth.t0_us * 1000 + k * 100'000'000LL;
    const Eigen::Vector3d pose = mapunc::testing::FixtureTruth::EgoPose(0.1 * k);
    m.ego_pose = {pose.x(), pose.y(), pose.z()};
    m.elements.push_back(Divider(1.75));
    if (k == kSkipped)
      for (double y : {-1.75, 5.25, -5.25}) m.elements.push_back(Divider(y));
    else
      in.predictions.push_back(EgoStraightOn(m.stamp_ns, m.ego_pose));
    in.maps.push_back(m);
  }
  const nlohmann::json out = DrawRunFigures(in);
  EXPECT_TRUE(out.contains("map_gt_vs_online")) << out.dump();
  EXPECT_TRUE(out.contains("prediction_modes")) << "the frame has no prediction: " << out.dump();
}

}  // namespace
}  // namespace mapunc::run
