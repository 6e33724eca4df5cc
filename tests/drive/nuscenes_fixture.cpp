#include "tests/drive/nuscenes_fixture.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <vector>

namespace mapunc::testing {

namespace fs = std::filesystem;
using Json = nlohmann::json;

namespace {

constexpr double kEgoRadius = 50.0, kEgoSpeed = 10.0;
constexpr double kCarRadius = 30.0, kCarSpeed = 8.0;
const char* const kCams[6] = {"CAM_FRONT", "CAM_FRONT_RIGHT", "CAM_FRONT_LEFT",
                              "CAM_BACK",  "CAM_BACK_LEFT",   "CAM_BACK_RIGHT"};

Json Quat(double yaw) { return Json::array({std::cos(yaw / 2), 0.0, 0.0, std::sin(yaw / 2)}); }

void WriteJson(const fs::path& p, const Json& j) {
  std::ofstream out(p);
  out << j.dump(1);
}

}  // namespace

Eigen::Vector3d FixtureTruth::EgoPose(double t) {
  const double w = kEgoSpeed / kEgoRadius, a = w * t;
  return {kEgoRadius * std::sin(a), kEgoRadius * (1 - std::cos(a)), a};
}
Eigen::Vector2d FixtureTruth::EgoVelocity(double t) {
  const double a = kEgoSpeed / kEgoRadius * t;
  return {kEgoSpeed * std::cos(a), kEgoSpeed * std::sin(a)};
}
Eigen::Vector3d FixtureTruth::CarPose(double t) {
  const double w = kCarSpeed / kCarRadius, a = w * t;
  return {10.0 + kCarRadius * std::sin(a), 6.0 + kCarRadius * (1 - std::cos(a)), a};
}
Eigen::Vector2d FixtureTruth::CarVelocity(double t) {
  const double a = kCarSpeed / kCarRadius * t;
  return {kCarSpeed * std::cos(a), kCarSpeed * std::sin(a)};
}

FixtureCounts WriteNuScenesFixture(const std::string& dataroot) {
  FixtureTruth truth;
  FixtureCounts counts;
  const fs::path root(dataroot);
  const fs::path tables = root / "v1.0-fixture";
  fs::create_directories(tables);
  fs::create_directories(root / "maps" / "expansion");
  for (const char* c : kCams) {
    fs::create_directories(root / "samples" / c);
    fs::create_directories(root / "sweeps" / c);
  }
  const int64_t t0 = truth.t0_us;
  const int n_samples = 5;
  const int64_t sample_dt = 500'000;
  const int64_t t_end = t0 + (n_samples - 1) * sample_dt;

  // A small JPEG shared by every frame.
  cv::Mat img(90, 160, CV_8UC3);
  for (int r = 0; r < img.rows; ++r)
    for (int c = 0; c < img.cols; ++c) img.at<cv::Vec3b>(r, c) = cv::Vec3b(c, r * 2, 128);
  std::vector<uchar> jpeg;
  cv::imencode(".jpg", img, jpeg);

  Json sensor = Json::array(), calibrated = Json::array();
  // Rig of reference/nuscenes-rig.md (scaled intrinsics for 160x90 images).
  const double rig[6][9] = {
      {1.7008, 0.0159, 1.5110, 0.499802, -0.503032, 0.499780, -0.497371, 1266.417, 816.267},
      {1.5508, -0.4934, 1.4957, 0.206035, -0.202694, 0.682451, -0.671361, 1260.847, 807.968},
      {1.5239, 0.4946, 1.5093, 0.675727, -0.673627, 0.212140, -0.211228, 1272.598, 826.615},
      {0.0283, 0.0035, 1.5791, 0.503787, -0.497402, -0.494185, 0.504550, 809.221, 829.220},
      {1.0357, 0.4848, 1.5910, 0.692419, -0.703162, -0.116483, 0.112033, 1256.741, 792.113},
      {1.0149, -0.4806, 1.5624, 0.122810, -0.132401, -0.700431, 0.690496, 1259.514, 807.253}};
  for (int c = 0; c < 6; ++c) {
    sensor.push_back({{"token", std::string("sensor-") + kCams[c]},
                      {"channel", kCams[c]},
                      {"modality", "camera"}});
    const double f = rig[c][7] / 10.0, cx = rig[c][8] / 10.0;
    calibrated.push_back({{"token", std::string("cs-") + kCams[c]},
                          {"sensor_token", std::string("sensor-") + kCams[c]},
                          {"translation", {rig[c][0], rig[c][1], rig[c][2]}},
                          {"rotation", {rig[c][3], rig[c][4], rig[c][5], rig[c][6]}},
                          {"camera_intrinsic", {{f, 0.0, cx}, {0.0, f, 45.0}, {0.0, 0.0, 1.0}}}});
  }
  sensor.push_back(
      {{"token", "sensor-LIDAR_TOP"}, {"channel", "LIDAR_TOP"}, {"modality", "lidar"}});
  calibrated.push_back({{"token", "cs-LIDAR_TOP"},
                        {"sensor_token", "sensor-LIDAR_TOP"},
                        {"translation", {0.94, 0.0, 1.84}},
                        {"rotation", Quat(-3.14159265358979323846 / 2)},
                        {"camera_intrinsic", Json::array()}});

  Json sample = Json::array();
  for (int k = 0; k < n_samples; ++k)
    sample.push_back({{"token", "sample-" + std::to_string(k)},
                      {"timestamp", t0 + k * sample_dt},
                      {"scene_token", "scene-0"},
                      {"prev", k == 0 ? "" : "sample-" + std::to_string(k - 1)},
                      {"next", k + 1 == n_samples ? "" : "sample-" + std::to_string(k + 1)}});

  Json sample_data = Json::array(), ego_pose = Json::array();
  auto add_ego = [&](const std::string& tok, int64_t t_us) {
    const Eigen::Vector3d p = FixtureTruth::EgoPose(1e-6 * (t_us - t0));
    ego_pose.push_back({{"token", tok},
                        {"timestamp", t_us},
                        {"translation", {p.x(), p.y(), 0.0}},
                        {"rotation", Quat(p.z())}});
  };
  auto sample_after = [&](int64_t t) {  // the keyframe sample a sweep belongs to
    int k = static_cast<int>(std::ceil(static_cast<double>(t - t0) / sample_dt - 1e-9));
    return "sample-" + std::to_string(std::min(std::max(k, 0), n_samples - 1));
  };
  for (int c = 0; c < 6; ++c) {
    std::vector<int64_t> times;
    for (int64_t t = t0 + c * 4000 - 12'000; t <= t_end + 12'000; t += 83'333) times.push_back(t);
    std::vector<int> key_of(times.size(), -1);
    for (int k = 0; k < n_samples; ++k) {
      size_t best = 0;
      for (size_t j = 1; j < times.size(); ++j)
        if (std::llabs(times[j] - (t0 + k * sample_dt)) <
            std::llabs(times[best] - (t0 + k * sample_dt)))
          best = j;
      key_of[best] = k;
    }
    for (size_t j = 0; j < times.size(); ++j) {
      const std::string tok = std::string("sd-") + kCams[c] + "-" + std::to_string(j);
      const bool key = key_of[j] >= 0;
      const std::string file = std::string(key ? "samples/" : "sweeps/") + kCams[c] + "/" +
                               "fixture__" + kCams[c] + "__" + std::to_string(times[j]) + ".jpg";
      std::ofstream(root / file, std::ios::binary)
          .write(reinterpret_cast<const char*>(jpeg.data()),
                 static_cast<std::streamsize>(jpeg.size()));
      add_ego("ep-" + tok, times[j]);
      sample_data.push_back(
          {{"token", tok},
           {"sample_token", key ? "sample-" + std::to_string(key_of[j]) : sample_after(times[j])},
           {"ego_pose_token", "ep-" + tok},
           {"calibrated_sensor_token", std::string("cs-") + kCams[c]},
           {"filename", file},
           {"fileformat", "jpg"},
           {"width", 160},
           {"height", 90},
           {"timestamp", times[j]},
           {"is_key_frame", key},
           {"prev", j == 0 ? "" : std::string("sd-") + kCams[c] + "-" + std::to_string(j - 1)},
           {"next", j + 1 == times.size()
                        ? ""
                        : std::string("sd-") + kCams[c] + "-" + std::to_string(j + 1)}});
      ++counts.camera_frames;
      counts.key_camera_frames += key;
    }
  }
  // Lidar at 20 Hz: ego poses only (its files are never opened).
  const int n_lidar = static_cast<int>((t_end - t0) / 50'000) + 1;
  for (int j = 0; j < n_lidar; ++j) {
    const int64_t t = t0 + j * 50'000;
    const std::string tok = "sd-LIDAR_TOP-" + std::to_string(j);
    add_ego("ep-" + tok, t);
    const bool key = j % 10 == 0;
    sample_data.push_back(
        {{"token", tok},
         {"sample_token", key ? "sample-" + std::to_string(j / 10) : sample_after(t)},
         {"ego_pose_token", "ep-" + tok},
         {"calibrated_sensor_token", "cs-LIDAR_TOP"},
         {"filename", "samples/LIDAR_TOP/fixture__LIDAR_TOP__" + std::to_string(t) + ".pcd.bin"},
         {"fileformat", "pcd"},
         {"width", 0},
         {"height", 0},
         {"timestamp", t},
         {"is_key_frame", key},
         {"prev", j == 0 ? "" : "sd-LIDAR_TOP-" + std::to_string(j - 1)},
         {"next", j + 1 == n_lidar ? "" : "sd-LIDAR_TOP-" + std::to_string(j + 1)}});
    ++counts.lidar_frames;
  }

  // Instances and annotations.
  struct Inst {
    std::string name, category;
    int first, last;
    Eigen::Vector3d size;
  };
  const std::vector<Inst> insts = {{"car", "cat-car", 0, 4, {1.9, 4.5, 1.6}},
                                   {"ped", "cat-ped", 1, 3, {0.6, 0.7, 1.8}},
                                   {"bike", "cat-bike", 2, 2, {0.7, 1.8, 1.4}},
                                   {"barrier", "cat-barrier", 0, 4, {2.0, 0.5, 1.0}}};
  Json instance = Json::array(), ann = Json::array();
  for (const Inst& in : insts) {
    auto tok = [&](int k) { return "ann-" + in.name + "-" + std::to_string(k); };
    instance.push_back({{"token", "inst-" + in.name},
                        {"category_token", in.category},
                        {"nbr_annotations", in.last - in.first + 1},
                        {"first_annotation_token", tok(in.first)},
                        {"last_annotation_token", tok(in.last)}});
    for (int k = in.first; k <= in.last; ++k) {
      const double t = 0.5 * k;
      Eigen::Vector3d p;
      double yaw = 0;
      if (in.name == "car") {
        const Eigen::Vector3d c = FixtureTruth::CarPose(t);
        p = {c.x(), c.y(), 0.8};
        yaw = c.z();
      } else if (in.name == "ped") {
        p = {5.0 + 1.4 * t, -4.0, 0.9};
      } else if (in.name == "bike") {
        p = {20.0, 5.0, 0.7};
        yaw = 3.0;
      } else {
        p = {15.0, -8.0, 0.5};
      }
      ann.push_back(
          {{"token", tok(k)},
           {"sample_token", "sample-" + std::to_string(k)},
           {"instance_token", "inst-" + in.name},
           {"visibility_token", std::to_string(1 + (k % 4))},
           {"attribute_tokens", in.name == "car" ? Json::array({"attr-moving"}) : Json::array()},
           {"translation", {p.x(), p.y(), p.z()}},
           {"size", {in.size.x(), in.size.y(), in.size.z()}},
           {"rotation", Quat(yaw)},
           {"prev", k == in.first ? "" : tok(k - 1)},
           {"next", k == in.last ? "" : tok(k + 1)},
           {"num_lidar_pts", 10},
           {"num_radar_pts", 0}});
      ++counts.annotations;
    }
  }

  WriteJson(tables / "sensor.json", sensor);
  WriteJson(tables / "calibrated_sensor.json", calibrated);
  WriteJson(tables / "sample.json", sample);
  WriteJson(tables / "sample_data.json", sample_data);
  WriteJson(tables / "ego_pose.json", ego_pose);
  WriteJson(tables / "instance.json", instance);
  WriteJson(tables / "sample_annotation.json", ann);
  WriteJson(
      tables / "category.json",
      Json::array(
          {{{"token", "cat-car"}, {"name", "vehicle.car"}, {"description", "car"}},
           {{"token", "cat-ped"}, {"name", "human.pedestrian.adult"}, {"description", "adult"}},
           {{"token", "cat-bike"}, {"name", "vehicle.bicycle"}, {"description", "bicycle"}},
           {{"token", "cat-barrier"},
            {"name", "movable_object.barrier"},
            {"description", "barrier"}}}));
  WriteJson(
      tables / "attribute.json",
      Json::array(
          {{{"token", "attr-moving"}, {"name", "vehicle.moving"}, {"description", "moving"}}}));
  Json vis = Json::array();
  const char* levels[4] = {"v0-40", "v40-60", "v60-80", "v80-100"};
  for (int i = 0; i < 4; ++i)
    vis.push_back(
        {{"token", std::to_string(i + 1)}, {"level", levels[i]}, {"description", levels[i]}});
  WriteJson(tables / "visibility.json", vis);
  WriteJson(tables / "log.json", Json::array({{{"token", "log-0"},
                                               {"logfile", "fixture-log"},
                                               {"vehicle", "fixture"},
                                               {"date_captured", "2020-09-13"},
                                               {"location", "test-town"}}}));
  WriteJson(tables / "map.json", Json::array({{{"token", "map-0"},
                                               {"log_tokens", {"log-0"}},
                                               {"category", "semantic_prior"},
                                               {"filename", "maps/fixture.png"}}}));
  WriteJson(tables / "scene.json",
            Json::array({{{"token", "scene-0"},
                          {"name", "scene-fixture"},
                          {"description", "Night, light traffic, turn"},
                          {"log_token", "log-0"},
                          {"nbr_samples", n_samples},
                          {"first_sample_token", "sample-0"},
                          {"last_sample_token", "sample-" + std::to_string(n_samples - 1)}}}));
  WriteStraightRoadExpansion((root / "maps" / "expansion" / "test-town.json").string());
  return counts;
}

void WriteStraightRoadExpansion(const std::string& path) {
  Json node = Json::array(), line = Json::array(), polygon = Json::array();
  int next_node = 0;
  auto add_nodes = [&](const std::vector<Eigen::Vector2d>& pts) {
    Json toks = Json::array();
    for (const auto& p : pts) {
      const std::string t = "n" + std::to_string(next_node++);
      node.push_back({{"token", t}, {"x", p.x()}, {"y", p.y()}});
      toks.push_back(t);
    }
    return toks;
  };
  auto add_polygon = [&](const std::string& tok, const std::vector<Eigen::Vector2d>& ext) {
    polygon.push_back(
        {{"token", tok}, {"exterior_node_tokens", add_nodes(ext)}, {"holes", Json::array()}});
  };
  auto add_line = [&](const std::string& tok, const std::vector<Eigen::Vector2d>& pts) {
    line.push_back({{"token", tok}, {"node_tokens", add_nodes(pts)}});
  };
  auto rect = [](double x0, double y0, double x1, double y1) {
    return std::vector<Eigen::Vector2d>{{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
  };
  add_polygon("p-road", rect(-100, -7, 100, 7));
  add_polygon("p-lane-a1", rect(-100, 0, 0, 3.5));
  add_polygon("p-lane-a2", rect(0, 0, 100, 3.5));
  add_polygon("p-lane-b", rect(-100, -3.5, 100, 0));
  add_polygon("p-cross-1", rect(10, -7, 14, 7));
  add_polygon("p-cross-2", rect(28, -7, 32, 7));
  add_line("l-road-div", {{-100, 0}, {100, 0}});
  add_line("l-lane-div", {{-100, 3.5}, {100, 3.5}});
  add_line("l-bulge", {{-50, 10}, {0, 20}, {50, 10}});
  auto straight = [](double x0, double y, double x1) {
    const double yaw = x1 > x0 ? 0.0 : 3.14159265358979323846;
    return Json::array({{{"start_pose", {x0, y, yaw}},
                         {"end_pose", {x1, y, yaw}},
                         {"shape", "LSR"},
                         {"radius", 999.0},
                         {"segment_length", {0.0, std::abs(x1 - x0), 0.0}}}});
  };
  Json j = {{"version", "1.3"},
            {"canvas_edge", {400.0, 400.0}},
            {"node", node},
            {"line", line},
            {"polygon", polygon},
            {"drivable_area", Json::array({{{"token", "da-0"}, {"polygon_tokens", {"p-road"}}}})},
            {"road_segment", Json::array({{{"token", "rs-0"},
                                           {"polygon_token", "p-road"},
                                           {"is_intersection", false},
                                           {"drivable_area_token", "da-0"}}})},
            {"road_block", Json::array()},
            {"lane", Json::array({{{"token", "lane-a1"},
                                   {"polygon_token", "p-lane-a1"},
                                   {"lane_type", "CAR"},
                                   {"left_lane_divider_segments", Json::array()},
                                   {"right_lane_divider_segments", Json::array()}},
                                  {{"token", "lane-a2"},
                                   {"polygon_token", "p-lane-a2"},
                                   {"lane_type", "CAR"},
                                   {"left_lane_divider_segments", Json::array()},
                                   {"right_lane_divider_segments", Json::array()}},
                                  {{"token", "lane-b"},
                                   {"polygon_token", "p-lane-b"},
                                   {"lane_type", "CAR"},
                                   {"left_lane_divider_segments", Json::array()},
                                   {"right_lane_divider_segments", Json::array()}}})},
            {"ped_crossing", Json::array({{{"token", "pc-1"}, {"polygon_token", "p-cross-1"}},
                                          {{"token", "pc-2"}, {"polygon_token", "p-cross-2"}}})},
            {"walkway", Json::array()},
            {"stop_line", Json::array()},
            {"carpark_area", Json::array()},
            {"road_divider", Json::array({{{"token", "rd-0"}, {"line_token", "l-road-div"}}})},
            {"lane_divider", Json::array({{{"token", "ld-0"},
                                           {"line_token", "l-lane-div"},
                                           {"lane_divider_segments", Json::array()}},
                                          {{"token", "ld-1"},
                                           {"line_token", "l-bulge"},
                                           {"lane_divider_segments", Json::array()}}})},
            {"traffic_light", Json::array()},
            {"lane_connector", Json::array()},
            {"arcline_path_3",
             {{"lane-a1", straight(-100, 1.75, 0)},
              {"lane-a2", straight(0, 1.75, 100)},
              {"lane-b", straight(100, -1.75, -100)}}},
            {"connectivity",
             {{"lane-a1", {{"incoming", Json::array()}, {"outgoing", {"lane-a2"}}}},
              {"lane-a2", {{"incoming", {"lane-a1"}}, {"outgoing", Json::array()}}},
              {"lane-b", {{"incoming", Json::array()}, {"outgoing", Json::array()}}}}}};
  WriteJson(path, j);
}

}  // namespace mapunc::testing
