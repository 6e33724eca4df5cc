// Drive generation (see drive_generator.hpp): worlds and traffic per scene,
// the 13 nuScenes tables, camera images rendered on a fixed thread partition,
// the map expansion with its basemap, and the true motion of every agent.
#include "synth/drive_generator.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <set>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "synth/camera_rig.hpp"
#include "synth/jpeg_encoder.hpp"
#include "synth/map_expansion_writer.hpp"
#include "synth/road_world.hpp"
#include "synth/traffic.hpp"
#include "synth/visibility.hpp"

namespace mapunc::synth {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

constexpr int64_t kKeyframeUs = 500000;  // 2 Hz samples
constexpr int kSweepsPerKeyframe = 6;    // cameras at 12 Hz
constexpr double kAnnotationRange = 50.0;
constexpr double kRenderRange = 130.0;
constexpr double kSceneSpacing = 1400.0;

double R6(double v) { return std::round(v * 1e6) / 1e6; }
double Seconds(std::chrono::steady_clock::time_point a) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - a).count();
}

Json Quat(const Eigen::Quaterniond& q) {
  return Json::array({R6(q.w()), R6(q.x()), R6(q.y()), R6(q.z())});
}
Json YawQuat(double yaw) { return Quat(QuatFromYaw(yaw)); }

/// Days since 1970-01-01 -> civil date (proleptic Gregorian).
void CivilFromDays(int64_t z, int& y, int& m, int& d) {
  z += 719468;
  const int64_t era = (z >= 0 ? z : z - 146096) / 146097;
  const int64_t doe = z - era * 146097;
  const int64_t yoe = (doe - doe / 1460 + doe / 36524 - doe / 146096) / 365;
  const int64_t doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
  const int64_t mp = (5 * doy + 2) / 153;
  d = static_cast<int>(doy - (153 * mp + 2) / 5 + 1);
  m = static_cast<int>(mp < 10 ? mp + 3 : mp - 9);
  y = static_cast<int>(yoe + era * 400 + (m <= 2));
}

struct SceneData {
  int index = 0;
  Condition cond = Condition::kDay;
  World world;
  Traffic traffic;
  std::string name, token, log_token, logfile, date;
  int64_t t0_us = 0;
  int n_samples = 0;
  std::vector<std::string> sample_tokens;
};

struct Frame {
  int scene = 0, cam = 0, j = 0;
  int64_t ts = 0;
  std::string token, filename;
  bool key = false;
};

void WriteJson(const fs::path& p, const Json& j) {
  std::ofstream f(p);
  if (!f) throw std::runtime_error("cannot write " + p.string());
  f << j.dump(0) << "\n";
  if (!f) throw std::runtime_error("write failed: " + p.string());
}

const std::vector<std::pair<const char*, const char*>>& Categories() {
  static const std::vector<std::pair<const char*, const char*>> k = {
      {"human.pedestrian.adult", "Adult subcategory."},
      {"human.pedestrian.child", "Child subcategory."},
      {"human.pedestrian.wheelchair", "Wheelchairs."},
      {"human.pedestrian.stroller", "Strollers."},
      {"human.pedestrian.personal_mobility", "Small electric or self-propelled vehicles."},
      {"human.pedestrian.police_officer", "Police officer."},
      {"human.pedestrian.construction_worker", "Construction worker."},
      {"animal", "All animals."},
      {"vehicle.car", "Vehicle designed primarily for personal use."},
      {"vehicle.motorcycle", "Gasoline or electric powered 2-wheeled vehicle."},
      {"vehicle.bicycle", "Human or electric powered 2-wheeled vehicle."},
      {"vehicle.bus.bendy", "Bendy bus subcategory."},
      {"vehicle.bus.rigid", "Rigid bus subcategory."},
      {"vehicle.truck", "Vehicles primarily designed to haul cargo."},
      {"vehicle.construction", "Vehicles primarily designed for construction."},
      {"vehicle.emergency.ambulance", "All types of ambulances."},
      {"vehicle.emergency.police", "All types of police vehicles."},
      {"vehicle.trailer", "Any vehicle trailer."},
      {"movable_object.barrier", "Temporary road barrier."},
      {"movable_object.trafficcone", "All types of traffic cones."},
      {"movable_object.pushable_pullable", "Objects that a pedestrian may push or pull."},
      {"movable_object.debris", "Movable debris or trash on the road."},
      {"static_object.bicycle_rack", "Area or device intended to park or secure bicycles."}};
  return k;
}

const std::vector<std::pair<const char*, const char*>>& Attributes() {
  static const std::vector<std::pair<const char*, const char*>> k = {
      {"vehicle.moving", "Vehicle is moving."},
      {"vehicle.stopped",
       "Vehicle, with a driver/rider in/on it, is currently stationary but has an intent to move."},
      {"vehicle.parked",
       "Vehicle is stationary (usually for longer duration) with no immediate intent to move."},
      {"cycle.with_rider", "There is a rider on the bicycle or motorcycle."},
      {"cycle.without_rider", "There is NO rider on the bicycle or motorcycle."},
      {"pedestrian.sitting_lying_down", "The human is sitting or lying down."},
      {"pedestrian.standing", "The human is standing."},
      {"pedestrian.moving", "The human is moving."}};
  return k;
}

class Generator {
 public:
  explicit Generator(const SynthOptions& o) : opt_(o), rig_(NuScenesRig()) {}

  SynthSummary Run() {
    const auto t_start = std::chrono::steady_clock::now();
    if (opt_.out_dir.empty()) throw std::runtime_error("no output directory");
    if (opt_.scenes < 1) throw std::runtime_error("--scenes must be >= 1");
    if (!(opt_.duration_s >= 1.0) || opt_.duration_s > 600.0)
      throw std::runtime_error("--duration-s must be in [1, 600]");
    if (opt_.conditions.empty()) throw std::runtime_error("no conditions");
    opt_.realism.Validate();
    root_ = opt_.out_dir;
    fs::create_directories(root_ / opt_.version);
    fs::create_directories(root_ / "maps" / "expansion");
    fs::create_directories(root_ / "mapunc_truth");
    for (const char* ch : kCameraChannels) {
      fs::create_directories(root_ / "samples" / ch);
      fs::create_directories(root_ / "sweeps" / ch);
    }
    cv::setNumThreads(1);  // our own fixed partition does the parallel work

    auto t = std::chrono::steady_clock::now();
    for (int k = 0; k < opt_.scenes; ++k) scenes_.push_back(MakeScene(k));
    summary_.world_s = Seconds(t);

    t = std::chrono::steady_clock::now();
    for (auto& s : scenes_) BuildSceneTables(s);
    WriteMaps();
    WriteStaticTables();
    WriteTables();
    for (const auto& s : scenes_) WriteTruth(s);
    summary_.tables_s = Seconds(t);

    t = std::chrono::steady_clock::now();
    if (opt_.write_images)
      for (const auto& s : scenes_) RenderScene(s);
    summary_.render_s = Seconds(t);
    if (opt_.write_images && !opt_.contact_sheet_prefix.empty()) WriteContactSheets();
    summary_.scenes = static_cast<int>(scenes_.size());
    summary_.total_s = Seconds(t_start);
    return summary_;
  }

 private:
  std::string Tok(const std::string& name) const { return MakeToken(opt_.seed, name); }

  SceneData MakeScene(int k) {
    SceneData s;
    s.index = k;
    s.cond = opt_.conditions[k % opt_.conditions.size()];
    s.n_samples = std::max(2, static_cast<int>(std::floor(opt_.duration_s * 2.0 + 1e-9)));
    const double sim_s = (s.n_samples - 1) * 0.5 + 0.2;
    Rng wr(opt_.seed, "scene/" + std::to_string(k) + "/world");
    WorldOptions wo;
    wo.origin = Vec2(700.0 + kSceneSpacing * k, 700.0);
    wo.route_length_m = 14.0 * sim_s + 30.0;
    const RealismOptions& re = opt_.realism;
    wo.parking_shoulder_chance = re.parking_shoulders;
    s.world = GenerateWorld(wr, wo);
    Rng rr(opt_.seed, "scene/" + std::to_string(k) + "/realism");
    ApplyRealism(s.world, re, rr);
    Rng tr(opt_.seed, "scene/" + std::to_string(k) + "/traffic");
    TrafficOptions to;
    to.duration_s = sim_s;
    to.density = opt_.density;
    to.truck_share = re.truck_share;
    to.bus_share = re.bus_share;
    to.parked_fill = re.parked_fill;
    to.parked_van_share = re.parked_large;
    s.traffic = SimulateTraffic(s.world, tr, to);
    // Time and names: one log per scene, local time +08:00.
    Rng clk(opt_.seed, "scene/" + std::to_string(k) + "/clock");
    const int64_t day = 18030 + static_cast<int64_t>(opt_.seed % 97) + k;  // from 2019-05-14
    const int local_h = s.cond == Condition::kNight ? 20 + clk.Int(3) : 9 + clk.Int(7);
    const int minute = clk.Int(60), second = clk.Int(60);
    const int64_t local_s = day * 86400 + local_h * 3600 + minute * 60 + second;
    s.t0_us = (local_s - 8 * 3600) * 1000000 + clk.Int(1000000);
    int y, mo, d;
    CivilFromDays(day, y, mo, d);
    char buf[64];
    std::snprintf(buf, sizeof(buf), "n015-%04d-%02d-%02d-%02d-%02d-%02d+0800", y, mo, d, local_h,
                  minute, second);
    s.logfile = buf;
    std::snprintf(buf, sizeof(buf), "%04d-%02d-%02d", y, mo, d);
    s.date = buf;
    std::snprintf(buf, sizeof(buf), "scene-%04d", k + 1);
    s.name = buf;
    s.token = Tok("scene/" + std::to_string(k));
    s.log_token = Tok("log/" + std::to_string(k));
    for (int i = 0; i < s.n_samples; ++i)
      s.sample_tokens.push_back(Tok("sample/" + std::to_string(k) + "/" + std::to_string(i)));
    switch (s.cond) {
      case Condition::kDay:
        ++summary_.day;
        break;
      case Condition::kNight:
        ++summary_.night;
        break;
      case Condition::kRain:
        ++summary_.rain;
        break;
    }
    summary_.agents += static_cast<int>(s.traffic.agents.size());
    return s;
  }

  double SceneTime(const SceneData& s, int64_t ts) const { return (ts - s.t0_us) * 1e-6; }

  // The body's motion on its suspension in scene `s` (body_motion.hpp).
  BodyMotion BodyOf(const SceneData& s) const {
    const double sigma = opt_.realism.body_pitch_deg * M_PI / 180.0;
    return BodyMotion(sigma, sigma, opt_.realism.body_heave_m,
                      Mix64(opt_.seed * 1000003ULL + s.index));
  }

  // The ego pose's rotation as nuScenes records it: the heading, and with body
  // motion the body's pitch and roll too (the translation stays on the ground).
  Json EgoRotation(const SceneData& s, double t, double yaw) const {
    if (opt_.realism.body_pitch_deg <= 0.0) return YawQuat(yaw);
    return Quat(QuatFromYaw(yaw) * BodyOf(s).At(t).Rotation());
  }

  void BuildSceneTables(SceneData& s) {
    const int k = s.index;
    const std::string ks = std::to_string(k);
    logs_.push_back(Json{{"token", s.log_token},
                         {"logfile", s.logfile},
                         {"vehicle", "n015"},
                         {"date_captured", s.date},
                         {"location", opt_.location}});
    std::string desc = std::string(ConditionName(s.cond)) + ", " + s.world.description;
    if (s.cond == Condition::kRain) desc += ", wet road";
    if (s.cond == Condition::kNight) desc += ", street lights";
    scene_rows_.push_back(Json{{"token", s.token},
                               {"log_token", s.log_token},
                               {"nbr_samples", s.n_samples},
                               {"first_sample_token", s.sample_tokens.front()},
                               {"last_sample_token", s.sample_tokens.back()},
                               {"name", s.name},
                               {"description", desc}});
    for (int i = 0; i < s.n_samples; ++i) {
      samples_.push_back(Json{{"token", s.sample_tokens[i]},
                              {"timestamp", s.t0_us + i * kKeyframeUs},
                              {"prev", i > 0 ? s.sample_tokens[i - 1] : ""},
                              {"next", i + 1 < s.n_samples ? s.sample_tokens[i + 1] : ""},
                              {"scene_token", s.token}});
      ++summary_.keyframes;
    }
    // Calibrated sensors of this log.
    std::vector<std::string> cs_tokens;
    for (int c = 0; c < 6; ++c) {
      const CameraCalibration& cam = rig_[c];
      const std::string t = Tok("calibrated_sensor/" + ks + "/" + std::to_string(c));
      cs_tokens.push_back(t);
      const auto& tr = cam.sensor_to_ego.translation;
      calibrated_.push_back(
          Json{{"token", t},
               {"sensor_token", Tok(std::string("sensor/") + kCameraChannels[c])},
               {"translation", {R6(tr.x()), R6(tr.y()), R6(tr.z())}},
               {"rotation", Quat(cam.sensor_to_ego.rotation)},
               {"camera_intrinsic", Json::array({Json::array({R6(cam.fx), 0.0, R6(cam.cx)}),
                                                 Json::array({0.0, R6(cam.fy), R6(cam.cy)}),
                                                 Json::array({0.0, 0.0, 1.0})})}});
    }
    // Camera frames: 12 Hz per camera, every 6th a keyframe.
    const int n_frames = (s.n_samples - 1) * kSweepsPerKeyframe + 1;
    for (int c = 0; c < 6; ++c) {
      std::vector<Frame> fr;
      for (int j = 0; j < n_frames; ++j) {
        Frame f;
        f.scene = k;
        f.cam = c;
        f.j = j;
        f.key = j % kSweepsPerKeyframe == 0;
        f.ts = s.t0_us + (static_cast<int64_t>(j) * kKeyframeUs) / kSweepsPerKeyframe +
               CameraExposureOffsetUs(c);
        f.token = Tok("sample_data/" + ks + "/" + std::to_string(c) + "/" + std::to_string(j));
        f.filename = std::string(f.key ? "samples/" : "sweeps/") + kCameraChannels[c] + "/" +
                     s.logfile + "__" + kCameraChannels[c] + "__" + std::to_string(f.ts) + ".jpg";
        fr.push_back(f);
      }
      for (int j = 0; j < n_frames; ++j) {
        const Frame& f = fr[j];
        const int sample =
            (j + kSweepsPerKeyframe - 1) / kSweepsPerKeyframe;  // this or the next keyframe
        const Pose2 ego = s.traffic.ego.PoseAt(SceneTime(s, f.ts), s.traffic.dt_s);
        ego_poses_.push_back(Json{{"token", f.token},
                                  {"timestamp", f.ts},
                                  {"rotation", EgoRotation(s, SceneTime(s, f.ts), ego.yaw)},
                                  {"translation", {R6(ego.x), R6(ego.y), 0.0}}});
        sample_data_.push_back(Json{{"token", f.token},
                                    {"sample_token", s.sample_tokens[sample]},
                                    {"ego_pose_token", f.token},
                                    {"calibrated_sensor_token", cs_tokens[c]},
                                    {"timestamp", f.ts},
                                    {"fileformat", "jpg"},
                                    {"is_key_frame", f.key},
                                    {"height", rig_[c].height},
                                    {"width", rig_[c].width},
                                    {"filename", f.filename},
                                    {"prev", j > 0 ? fr[j - 1].token : ""},
                                    {"next", j + 1 < n_frames ? fr[j + 1].token : ""}});
        ++summary_.images;
        if (!f.key) ++summary_.sweeps;
      }
      frames_.insert(frames_.end(), fr.begin(), fr.end());
    }
    BuildAnnotations(s);
  }

  void BuildAnnotations(SceneData& s) {
    const std::string ks = std::to_string(s.index);
    const auto& agents = s.traffic.agents;
    const double dt = s.traffic.dt_s;
    std::vector<std::vector<Json>> per_agent(agents.size());
    for (int i = 0; i < s.n_samples; ++i) {
      const double t = i * 0.5;
      const Pose2 ego = s.traffic.ego.PoseAt(t, dt);
      std::vector<OccluderBox> boxes;
      std::vector<int> agent_of_box;
      for (size_t a = 0; a < agents.size(); ++a) {
        if (!agents[a].ExistsAt(t, dt)) continue;
        const Pose2 p = agents[a].PoseAt(t, dt);
        if (std::hypot(p.x - ego.x, p.y - ego.y) > kRenderRange) continue;
        boxes.push_back({p, agents[a].length_m / 2, agents[a].width_m / 2, agents[a].height_m});
        agent_of_box.push_back(static_cast<int>(a));
      }
      for (const auto& b : s.world.buildings)
        if (std::hypot(b.pose.x - ego.x, b.pose.y - ego.y) < kRenderRange)
          boxes.push_back({b.pose, b.length_m / 2, b.width_m / 2, b.height_m}),
              agent_of_box.push_back(-1);
      for (size_t bi = 0; bi < boxes.size(); ++bi) {
        const int a = agent_of_box[bi];
        if (a < 0) continue;
        const AgentTrack& tr = agents[a];
        const Pose2 p = boxes[bi].pose;
        const double d = std::hypot(p.x - ego.x, p.y - ego.y);
        if (d > kAnnotationRange) continue;
        const double vis = VisibleFraction(static_cast<int>(bi), boxes, ego, rig_);
        const double speed = tr.SpeedAt(t, dt);
        std::string attr;
        if (tr.kind == AgentKind::kPedestrian)
          attr = speed > 0.2 ? "pedestrian.moving" : "pedestrian.standing";
        else
          attr =
              tr.parked ? "vehicle.parked" : (speed > 0.3 ? "vehicle.moving" : "vehicle.stopped");
        // No lidar is simulated: an estimate from size, distance and visibility.
        const double area = 0.5 * (tr.length_m + tr.width_m) * tr.height_m;
        const int lidar = static_cast<int>(std::lround(vis * 6000.0 * area / std::max(4.0, d * d)));
        Json row{{"token", Tok("sample_annotation/" + ks + "/" + std::to_string(a) + "/" +
                               std::to_string(i))},
                 {"sample_token", s.sample_tokens[i]},
                 {"instance_token", Tok("instance/" + ks + "/" + std::to_string(a))},
                 {"visibility_token", VisibilityToken(vis)},
                 {"attribute_tokens", Json::array({Tok(std::string("attribute/") + attr)})},
                 {"translation", {R6(p.x), R6(p.y), R6(tr.height_m / 2)}},
                 {"size", {R6(tr.width_m), R6(tr.length_m), R6(tr.height_m)}},
                 {"rotation", YawQuat(p.yaw)},
                 {"prev", ""},
                 {"next", ""},
                 {"num_lidar_pts", lidar},
                 {"num_radar_pts", 0}};
        per_agent[a].push_back(std::move(row));
      }
    }
    for (size_t a = 0; a < agents.size(); ++a) {
      auto& rows = per_agent[a];
      if (rows.empty()) continue;
      for (size_t i = 0; i < rows.size(); ++i) {
        if (i > 0) rows[i]["prev"] = rows[i - 1]["token"];
        if (i + 1 < rows.size()) rows[i]["next"] = rows[i + 1]["token"];
      }
      const std::string inst = Tok("instance/" + ks + "/" + std::to_string(a));
      instances_.push_back(
          Json{{"token", inst},
               {"category_token", Tok(std::string("category/") + agents[a].category)},
               {"nbr_annotations", static_cast<int>(rows.size())},
               {"first_annotation_token", rows.front()["token"]},
               {"last_annotation_token", rows.back()["token"]}});
      for (auto& r : rows) annotations_.push_back(std::move(r));
      annotated_.insert({s.index, static_cast<int>(a)});
      summary_.annotations += static_cast<int>(rows.size());
      ++summary_.instances;
    }
  }

  void WriteStaticTables() {
    for (const auto& [name, desc] : Categories())
      categories_.push_back(Json{
          {"token", Tok(std::string("category/") + name)}, {"name", name}, {"description", desc}});
    for (const auto& [name, desc] : Attributes())
      attributes_.push_back(Json{
          {"token", Tok(std::string("attribute/") + name)}, {"name", name}, {"description", desc}});
    visibility_ =
        Json::array({Json{{"description", "visibility of whole object is between 0 and 40%"},
                          {"token", "1"},
                          {"level", "v0-40"}},
                     Json{{"description", "visibility of whole object is between 40 and 60%"},
                          {"token", "2"},
                          {"level", "v40-60"}},
                     Json{{"description", "visibility of whole object is between 60 and 80%"},
                          {"token", "3"},
                          {"level", "v60-80"}},
                     Json{{"description", "visibility of whole object is between 80 and 100%"},
                          {"token", "4"},
                          {"level", "v80-100"}}});
    for (const char* ch : kCameraChannels)
      sensors_.push_back(Json{
          {"token", Tok(std::string("sensor/") + ch)}, {"channel", ch}, {"modality", "camera"}});
  }

  void WriteMaps() {
    std::vector<const World*> worlds;
    Vec2 hi(0, 0);
    for (const auto& s : scenes_) {
      worlds.push_back(&s.world);
      hi = hi.cwiseMax(s.world.max_xy);
    }
    const Vec2 canvas = (hi + Vec2(200, 200)).array().ceil();
    WriteMapExpansion(worlds, opt_.seed, canvas,
                      (root_ / "maps" / "expansion" / (opt_.location + ".json")).string());
    const std::string map_token = Tok("map/" + opt_.location);
    const std::string png = "maps/" + map_token + ".png";
    WriteBasemapPng(worlds, canvas, 0.5, (root_ / png).string());
    Json logs = Json::array();
    for (const auto& s : scenes_) logs.push_back(s.log_token);
    maps_.push_back(Json{{"category", "semantic_prior"},
                         {"token", map_token},
                         {"filename", png},
                         {"log_tokens", logs}});
  }

  void WriteTables() {
    const fs::path v = root_ / opt_.version;
    WriteJson(v / "attribute.json", attributes_);
    WriteJson(v / "calibrated_sensor.json", calibrated_);
    WriteJson(v / "category.json", categories_);
    WriteJson(v / "ego_pose.json", ego_poses_);
    WriteJson(v / "instance.json", instances_);
    WriteJson(v / "log.json", logs_);
    WriteJson(v / "map.json", maps_);
    WriteJson(v / "sample.json", samples_);
    WriteJson(v / "sample_annotation.json", annotations_);
    WriteJson(v / "sample_data.json", sample_data_);
    WriteJson(v / "scene.json", scene_rows_);
    WriteJson(v / "sensor.json", sensors_);
    WriteJson(v / "visibility.json", visibility_);
  }

  /// True 10 Hz motion of the ego and every agent (global frame), outside the v1.0 folder.
  void WriteTruth(const SceneData& s) const {
    const double dt = s.traffic.dt_s;
    const int n = (s.n_samples - 1) * 5 + 1;
    Json ts = Json::array();
    for (int i = 0; i < n; ++i) ts.push_back(s.t0_us + static_cast<int64_t>(i) * 100000);
    auto track_json = [&](const AgentTrack& tr, Json& j) {
      Json x = Json::array(), y = Json::array(), yaw = Json::array(), v = Json::array();
      int first = -1;
      for (int i = 0; i < n; ++i) {
        const double t = i * 0.1;
        if (!tr.ExistsAt(t, dt)) {
          if (first >= 0) break;
          continue;
        }
        if (first < 0) first = i;
        const Pose2 p = tr.PoseAt(t, dt);
        x.push_back(R6(p.x));
        y.push_back(R6(p.y));
        yaw.push_back(R6(p.yaw));
        v.push_back(R6(tr.SpeedAt(t, dt)));
      }
      j["first_index"] = std::max(0, first);
      j["x"] = x;
      j["y"] = y;
      j["yaw"] = yaw;
      j["speed_mps"] = v;
    };
    Json out;
    out["scene_token"] = s.token;
    out["scene_name"] = s.name;
    out["condition"] = ConditionName(s.cond);
    out["frame"] = "global map frame of maps/expansion (metres, yaw counter-clockwise from +x)";
    out["rate_hz"] = 10;
    out["timestamps_us"] = ts;
    Json ego;
    ego["size_wlh"] = {s.traffic.ego.width_m, s.traffic.ego.length_m, s.traffic.ego.height_m};
    track_json(s.traffic.ego, ego);
    out["ego"] = ego;
    Json agents = Json::array();
    for (size_t a = 0; a < s.traffic.agents.size(); ++a) {
      const AgentTrack& tr = s.traffic.agents[a];
      Json j;
      const bool annotated = annotated_.count({s.index, static_cast<int>(a)}) > 0;
      j["instance_token"] =
          annotated ? Tok("instance/" + std::to_string(s.index) + "/" + std::to_string(a)) : "";
      j["category"] = tr.category;
      j["parked"] = tr.parked;
      j["size_wlh"] = {R6(tr.width_m), R6(tr.length_m), R6(tr.height_m)};
      track_json(tr, j);
      agents.push_back(j);
    }
    out["agents"] = agents;
    WriteJson(root_ / "mapunc_truth" / (s.name + ".json"), out);
  }

  void RenderScene(const SceneData& s) {
    // Texture covers the ego's surroundings over the whole scene.
    Vec2 lo(1e18, 1e18), hi(-1e18, -1e18);
    for (const auto& p : s.traffic.ego.poses) {
      lo = lo.cwiseMin(Vec2(p.x, p.y));
      hi = hi.cwiseMax(Vec2(p.x, p.y));
    }
    lo = (lo - Vec2(95, 95)).cwiseMax(s.world.min_xy);
    hi = (hi + Vec2(95, 95)).cwiseMin(s.world.max_xy);
    RenderOptions ro;
    ro.threads = std::max(1, opt_.threads);
    ro.paint_wear = opt_.realism.paint_wear;
    ro.boot_lid = opt_.realism.boot_lid;
    Rng gains(opt_.seed, "scene/" + std::to_string(s.index) + "/camera-gains");
    if (opt_.realism.exposure_ev > 0.0 || opt_.realism.white_balance > 0.0)
      ro.camera_gains = CameraGains(opt_.realism, gains, static_cast<int>(rig_.size()));
    const SceneRenderer renderer(s.world, s.cond, Mix64(opt_.seed * 1000003ULL + s.index), rig_, lo,
                                 hi, ro);
    const BodyMotion body = BodyOf(s);
    std::vector<const Frame*> work;
    for (const auto& f : frames_)
      if (f.scene == s.index) work.push_back(&f);
    const int n_threads = std::max(1, opt_.threads);
    std::vector<std::string> errors(n_threads);
    auto worker = [&](int w) {
      cv::Mat img;
      std::vector<RenderBox> boxes;
      try {
        JpegEncoder jpeg(opt_.jpeg_quality);
        for (size_t i = w; i < work.size(); i += n_threads) {
          const Frame& f = *work[i];
          const double t = SceneTime(s, f.ts);
          const Pose2 ego = s.traffic.ego.PoseAt(t, s.traffic.dt_s);
          BoxesAt(s.traffic, t, ego, kRenderRange, &boxes);
          renderer.Render(f.cam, ego, boxes,
                          Mix64(static_cast<uint64_t>(f.ts) ^ (f.cam * 0x9E37ULL)), img,
                          body.At(t));
          const std::vector<uint8_t>& buf = jpeg.Encode(img);
          std::ofstream out(root_ / f.filename, std::ios::binary);
          out.write(reinterpret_cast<const char*>(buf.data()),
                    static_cast<std::streamsize>(buf.size()));
          if (!out) throw std::runtime_error("cannot write " + (root_ / f.filename).string());
        }
      } catch (const std::exception& e) {
        errors[w] = e.what();
      }
    };
    std::vector<std::thread> pool;
    for (int w = 1; w < n_threads; ++w) pool.emplace_back(worker, w);
    worker(0);
    for (auto& th : pool) th.join();
    for (const auto& e : errors)
      if (!e.empty()) throw std::runtime_error(e);
  }

  void WriteContactSheets() const {
    static const int kLayout[6] = {2, 0, 1, 4, 3, 5};  // FL F FR / BL B BR (rig order indices)
    std::set<int> done;
    for (const auto& s : scenes_) {
      if (!done.insert(static_cast<int>(s.cond)).second) continue;
      const int j = (s.n_samples / 2) * kSweepsPerKeyframe;
      const int tw = 640, th = 360;
      cv::Mat sheet(2 * th, 3 * tw, CV_8UC3, cv::Scalar(0, 0, 0));
      for (int slot = 0; slot < 6; ++slot) {
        const int cam = kLayout[slot];
        for (const auto& f : frames_) {
          if (f.scene != s.index || f.cam != cam || f.j != j) continue;
          cv::Mat img = cv::imread((root_ / f.filename).string(), cv::IMREAD_COLOR);
          if (img.empty()) throw std::runtime_error("cannot read back " + f.filename);
          cv::Mat small;
          cv::resize(img, small, cv::Size(tw, th), 0, 0, cv::INTER_AREA);
          cv::putText(small, kCameraChannels[cam], cv::Point(10, 26), cv::FONT_HERSHEY_SIMPLEX, 0.7,
                      cv::Scalar(255, 255, 255), 2, cv::LINE_AA);
          small.copyTo(sheet(cv::Rect((slot % 3) * tw, (slot / 3) * th, tw, th)));
        }
      }
      const std::string path = opt_.contact_sheet_prefix + "_" + ConditionName(s.cond) + ".jpg";
      if (!cv::imwrite(path, sheet, {cv::IMWRITE_JPEG_QUALITY, 80}))
        throw std::runtime_error("cannot write " + path);
    }
  }

  SynthOptions opt_;
  std::vector<CameraCalibration> rig_;
  fs::path root_;
  SynthSummary summary_;
  std::vector<SceneData> scenes_;
  std::vector<Frame> frames_;
  std::set<std::pair<int, int>> annotated_;
  Json attributes_ = Json::array(), calibrated_ = Json::array(), categories_ = Json::array(),
       ego_poses_ = Json::array(), instances_ = Json::array(), logs_ = Json::array(),
       maps_ = Json::array(), samples_ = Json::array(), annotations_ = Json::array(),
       sample_data_ = Json::array(), scene_rows_ = Json::array(), sensors_ = Json::array(),
       visibility_ = Json::array();
};

}  // namespace

SynthOptions PresetOptions(const std::string& name) {
  if (name == "default") {
    SynthOptions o;
    // 6 x 15 s (2 day, 2 night, 2 rain): what two threads generate in well
    // under a minute here (measured figures in docs/synth.md).
    o.seed = 1;
    o.scenes = 6;
    o.duration_s = 15.0;
    o.conditions = {Condition::kDay, Condition::kNight, Condition::kRain};
    return o;
  }
  if (name == "realistic") {
    // The default drive's scenes, with the failure modes of real frames (docs/synth.md).
    SynthOptions o = PresetOptions("default");
    o.realism = RealisticAmounts();
    return o;
  }
  throw std::invalid_argument("unknown preset '" + name + "' (known: default, realistic)");
}

std::vector<Condition> ParseConditions(const std::string& list) {
  std::vector<Condition> out;
  std::stringstream ss(list);
  std::string w;
  while (std::getline(ss, w, ',')) {
    if (w == "day")
      out.push_back(Condition::kDay);
    else if (w == "night")
      out.push_back(Condition::kNight);
    else if (w == "rain")
      out.push_back(Condition::kRain);
    else
      throw std::invalid_argument("unknown condition '" + w + "' (day, night, rain)");
  }
  if (out.empty()) throw std::invalid_argument("empty condition list");
  return out;
}

SynthSummary GenerateDrive(const SynthOptions& options) { return Generator(options).Run(); }

}  // namespace mapunc::synth
