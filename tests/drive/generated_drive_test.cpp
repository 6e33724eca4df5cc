// The reader and the 10 Hz resampler on a drive from the generator
// (`mapunc synth --out TMP --seed 3 --scenes 1 --duration-s 4`), whose true
// 10 Hz motion is in TMP/mapunc_truth/<scene>.json. Skipped when build/bin/mapunc
// is not built. Prints the measured errors (docs/drive.md quotes them).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>

#include "drive/nuscenes_drive.hpp"
#include "drive/track_resampler.hpp"
#include "tests/common/scratch_dir.hpp"

namespace mapunc::drive {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;

const std::string& GeneratedDrive() {
  static const std::string root = [] {
    // MAPUNC_RESAMPLE_DRIVE=DIR measures an existing drive instead (docs/drive.md figures).
    if (const char* env = std::getenv("MAPUNC_RESAMPLE_DRIVE")) return std::string(env);
    const std::string bin = std::string(MAPUNC_BIN_DIR) + "/mapunc";  // a build dependency
    const fs::path p = mapunc::testing::ScratchRoot() / "generated";
    fs::remove_all(p);
    const std::string cmd = bin + " synth --out " + p.string() +
                            " --seed 3 --scenes 1 --duration-s 4 > " + p.string() + ".log 2>&1";
    if (std::system(cmd.c_str()) != 0) return std::string();
    return p.string();
  }();
  return root;
}

std::string VersionOf(const std::string& root) {
  for (const auto& e : fs::directory_iterator(root))
    if (e.is_directory() && e.path().filename().string().rfind("v1.0-", 0) == 0)
      return e.path().filename().string();
  return "";
}

Json ReadTable(const std::string& root, const std::string& name) {
  std::ifstream in(root + "/" + VersionOf(root) + "/" + name + ".json");
  return Json::parse(in);
}

// The generator is a build dependency of this test: no drive is a failure.
#define NEED_DRIVE() \
  ASSERT_FALSE(GeneratedDrive().empty()) << "`mapunc synth` failed (see its .log in the scratch dir)"

TEST(GeneratedDrive, ReaderCountsAndOrderMatchTheTables) {
  NEED_DRIVE();
  const std::string root = GeneratedDrive();
  const NuScenesDrive d = NuScenesDrive::Load(root, VersionOf(root));
  const Json scenes = ReadTable(root, "scene"), samples = ReadTable(root, "sample"),
             sd = ReadTable(root, "sample_data"), ann = ReadTable(root, "sample_annotation"),
             cs = ReadTable(root, "calibrated_sensor"), sensor = ReadTable(root, "sensor");
  ASSERT_EQ(d.scenes().size(), scenes.size());
  size_t n_samples = 0, n_ann = 0;
  for (const SceneInfo& s : d.scenes()) {
    n_samples += s.samples.size();
    for (const Sample& smp : s.samples) n_ann += smp.annotations.size();
    for (size_t i = 1; i < s.camera_frames.size(); ++i)
      EXPECT_LE(s.camera_frames[i - 1].timestamp_us, s.camera_frames[i].timestamp_us);
  }
  EXPECT_EQ(n_samples, samples.size());
  EXPECT_EQ(n_ann, ann.size());
  // Camera rows of sample_data = camera frames read.
  std::map<std::string, std::string> modality_of_sensor, sensor_of_cs;
  for (const Json& r : sensor) modality_of_sensor[r["token"]] = r["modality"];
  for (const Json& r : cs) sensor_of_cs[r["token"]] = r["sensor_token"];
  size_t cam_rows = 0, key_rows = 0;
  for (const Json& r : sd)
    if (modality_of_sensor[sensor_of_cs[r["calibrated_sensor_token"]]] == "camera") {
      ++cam_rows;
      key_rows += r["is_key_frame"].get<bool>();
    }
  EXPECT_EQ(d.CameraFrameCount(), cam_rows);
  size_t keys = 0;
  for (const SceneInfo& s : d.scenes())
    for (const CameraFrame& f : s.camera_frames) {
      keys += f.is_key_frame;
      ASSERT_TRUE(fs::exists(f.image_path)) << f.image_path;
    }
  EXPECT_EQ(keys, key_rows);
  // Chains: each camera's frames are one prev/next chain in timestamp order.
  std::map<std::string, Json> by_token;
  for (const Json& r : sd) by_token[r["token"]] = r;
  for (const SceneInfo& s : d.scenes())
    for (int c = 0; c < 6; ++c) {
      const auto& idx = s.FramesOfCamera(c);
      for (size_t i = 1; i < idx.size(); ++i)
        EXPECT_EQ(by_token[s.camera_frames[idx[i - 1]].token]["next"].get<std::string>(),
                  s.camera_frames[idx[i]].token);
    }
}

struct ErrorStats {
  std::vector<double> pos, speed, yaw;
  void Print(const char* what) const {
    auto q = [](std::vector<double> v, double f) {
      if (v.empty()) return 0.0;
      std::sort(v.begin(), v.end());
      return v[std::min(v.size() - 1, static_cast<size_t>(f * v.size()))];
    };
    auto mean = [](const std::vector<double>& v) {
      double s = 0;
      for (double x : v) s += x;
      return v.empty() ? 0.0 : s / v.size();
    };
    std::printf(
        "%-28s n=%zu  pos mean %.3f p95 %.3f max %.3f m | speed mean %.3f p95 %.3f max %.3f m/s | "
        "yaw mean %.4f p95 %.4f max %.4f rad\n",
        what, pos.size(), mean(pos), q(pos, 0.95), q(pos, 1.0), mean(speed), q(speed, 0.95),
        q(speed, 1.0), mean(yaw), q(yaw, 0.95), q(yaw, 1.0));
  }
  double P95Pos() const {
    std::vector<double> v = pos;
    std::sort(v.begin(), v.end());
    return v.empty() ? 0.0 : v[static_cast<size_t>(0.95 * (v.size() - 1))];
  }
  double P95Speed() const {
    std::vector<double> v = speed;
    std::sort(v.begin(), v.end());
    return v.empty() ? 0.0 : v[static_cast<size_t>(0.95 * (v.size() - 1))];
  }
};

// Compares resampled agents and ego with the generator's true 10 Hz motion.
void Measure(InterpolationMethod method, ErrorStats& agents, ErrorStats& moving, ErrorStats& ego) {
  const std::string root = GeneratedDrive();
  const NuScenesDrive d = NuScenesDrive::Load(root, VersionOf(root));
  for (const SceneInfo& s : d.scenes()) {
    std::ifstream in(root + "/mapunc_truth/" + s.name + ".json");
    const Json truth = Json::parse(in);
    ResampleOptions o;
    o.method = method;
    const TrackResampler r(s, o);
    std::map<std::string, uint32_t> id_of;
    for (const Sample& smp : s.samples)
      for (const Annotation& a : smp.annotations) id_of[a.instance_token] = a.instance_id;
    const auto& ts = truth["timestamps_us"];
    for (size_t i = 0; i < ts.size(); ++i) {
      const int64_t t_ns = ts[i].get<int64_t>() * 1000;
      if (t_ns < r.TickStamps().front() || t_ns > r.TickStamps().back()) continue;
      const TrackedObjects objs = r.TracksAt(t_ns);
      std::map<uint32_t, const AgentState*> by_id;
      for (const auto& a : objs.agents) by_id[a.id] = &a;
      for (const Json& a : truth["agents"]) {
        const std::string tok = a["instance_token"];
        if (tok.empty() || !id_of.count(tok)) continue;
        const int k = static_cast<int>(i) - a["first_index"].get<int>();
        if (k < 0 || k >= static_cast<int>(a["x"].size())) continue;
        auto it = by_id.find(id_of[tok]);
        if (it == by_id.end()) continue;  // outside the annotated span
        const AgentState& st = *it->second;
        agents.pos.push_back(
            std::hypot(st.x_m - a["x"][k].get<double>(), st.y_m - a["y"][k].get<double>()));
        agents.speed.push_back(
            std::abs(std::hypot(st.vx_mps, st.vy_mps) - a["speed_mps"][k].get<double>()));
        agents.yaw.push_back(std::abs(WrapAngle(st.yaw_rad - a["yaw"][k].get<double>())));
        if (a["speed_mps"][k].get<double>() > 0.5) {
          moving.pos.push_back(agents.pos.back());
          moving.speed.push_back(agents.speed.back());
          moving.yaw.push_back(agents.yaw.back());
        }
      }
      const Json& e = truth["ego"];
      const int k = static_cast<int>(i) - e["first_index"].get<int>();
      if (k >= 0 && k < static_cast<int>(e["x"].size())) {
        const EgoState es = r.EgoAt(t_ns);
        ego.pos.push_back(std::hypot(es.pose.translation.x() - e["x"][k].get<double>(),
                                     es.pose.translation.y() - e["y"][k].get<double>()));
        ego.speed.push_back(
            std::abs(std::hypot(es.vx_mps, es.vy_mps) - e["speed_mps"][k].get<double>()));
        ego.yaw.push_back(std::abs(WrapAngle(YawOf(es.pose.rotation) - e["yaw"][k].get<double>())));
      }
    }
  }
}

// Stated tolerances (docs/drive.md), 95th percentile over agents and ticks:
// cubic Hermite 0.10 m and 0.5 m/s; linear 0.15 m and 0.8 m/s. Ego (dense
// poses): 0.02 m and 0.2 m/s.
TEST(GeneratedDrive, ResampledTracksWithinToleranceOfTrueMotion) {
  NEED_DRIVE();
  ErrorStats hermite, linear, ego, ego_lin, moving_h, moving_l;
  Measure(InterpolationMethod::kCubicHermite, hermite, moving_h, ego);
  Measure(InterpolationMethod::kLinear, linear, moving_l, ego_lin);
  hermite.Print("agents, cubic Hermite");
  moving_h.Print("moving agents, Hermite");
  linear.Print("agents, linear (trajdata)");
  moving_l.Print("moving agents, linear");
  ego.Print("ego, dense poses");
  ASSERT_GT(hermite.pos.size(), 100u);
  EXPECT_LT(hermite.P95Pos(), 0.10);
  EXPECT_LT(hermite.P95Speed(), 0.5);
  EXPECT_LT(linear.P95Pos(), 0.15);
  EXPECT_LT(linear.P95Speed(), 0.8);
  if (!moving_h.pos.empty()) {
    EXPECT_LT(moving_h.P95Pos(), 0.15);
    EXPECT_LT(moving_h.P95Speed(), 0.8);
  }
  ASSERT_GT(ego.pos.size(), 10u);
  EXPECT_LT(ego.P95Pos(), 0.02);
  EXPECT_LT(ego.P95Speed(), 0.2);
}

}  // namespace
}  // namespace mapunc::drive
