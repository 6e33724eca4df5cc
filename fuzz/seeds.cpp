#include "fuzz/seeds.hpp"

#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <sstream>
#include <stdexcept>

#include "dds/cdr_codec.hpp"
#include "dds/topic_probe.hpp"
#include "dds/topic_registry.hpp"

namespace mapunc::fuzz {
namespace {

using Bytes = std::vector<uint8_t>;

template <class T>
Bytes Cdr(uint8_t selector, const std::string& topic, uint32_t index = 3) {
  T sample;
  dds::FillSynthetic(sample, index, topic);
  Bytes out = dds::SerializeCdr(sample);
  out.insert(out.begin(), selector);
  return out;
}

Bytes Text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("fuzz seeds: cannot read " + path);
  std::ostringstream ss;
  ss << in.rdbuf();
  const std::string s = ss.str();
  return Bytes(s.begin(), s.end());
}

Bytes FromString(const std::string& s) { return Bytes(s.begin(), s.end()); }

Bytes Jpeg(uint8_t selector, int w, int h, bool color, std::vector<int> params) {
  cv::Mat img(h, w, color ? CV_8UC3 : CV_8UC1);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const uint8_t v = static_cast<uint8_t>((x * 9 + y * 5 + ((x / 8 + y / 8) % 2) * 60) % 256);
      if (color)
        img.at<cv::Vec3b>(y, x) = cv::Vec3b(v, static_cast<uint8_t>(255 - v), static_cast<uint8_t>(x * 4));
      else
        img.at<uint8_t>(y, x) = v;
    }
  Bytes out;
  cv::imencode(".jpg", img, out, params);
  out.insert(out.begin(), selector);
  return out;
}

}  // namespace

const std::vector<std::string>& TargetNames() {
  static const std::vector<std::string> kNames = {"cdr_decode", "adapters", "jpeg", "config_yaml",
                                                  "nuscenes_table"};
  return kNames;
}

std::vector<Bytes> SeedsFor(const std::string& target, const std::string& source_dir) {
  namespace msg = mapunc::msg;
  const std::string cam = dds::CameraImageTopic("CAM_FRONT");
  if (target == "cdr_decode") {
    // A camera frame of the synthetic publisher is 4.3 MB: a small one instead.
    msg::CameraImage small;
    dds::FillSynthetic(small, 1, cam);
    small.width_px(8);
    small.height_px(4);
    small.data(Bytes(8 * 4 * 3, 7));
    Bytes image = dds::SerializeCdr(small);
    image.insert(image.begin(), 1);
    return {Cdr<msg::CameraRig>(0, dds::kCameraRigTopic),
            image,
            Cdr<msg::EgoState>(2, dds::kEgoStateTopic),
            Cdr<msg::TrackedObjects>(3, dds::kTracksTopic),
            Cdr<msg::ProbVectorMap>(4, dds::kMapTopic),
            Cdr<msg::PredictedTrajectories>(5, dds::kPredictionsTopic),
            Cdr<msg::ServiceHealth>(6, dds::kHealthTopic)};
  }
  if (target == "adapters")
    return {Cdr<msg::CameraRig>(0, dds::kCameraRigTopic),
            Cdr<msg::EgoState>(1, dds::kEgoStateTopic),
            Cdr<msg::TrackedObjects>(2, dds::kTracksTopic),
            Cdr<msg::ProbVectorMap>(3, dds::kMapTopic),
            Cdr<msg::PredictedTrajectories>(4, dds::kPredictionsTopic)};
  if (target == "jpeg")
    return {Jpeg(0, 64, 48, true, {cv::IMWRITE_JPEG_QUALITY, 85}),
            Jpeg(1, 33, 17, false, {cv::IMWRITE_JPEG_QUALITY, 50}),
            Jpeg(2, 80, 60, true, {cv::IMWRITE_JPEG_PROGRESSIVE, 1}),
            Jpeg(3, 40, 30, true, {cv::IMWRITE_JPEG_RST_INTERVAL, 2})};
  if (target == "config_yaml")
    return {Text(source_dir + "/configs/mapper.yaml"), Text(source_dir + "/configs/predictor.yaml"),
            Text(source_dir + "/configs/bridge.yaml"),
            FromString("dds:\n  domain_id: 3\n  profiles_file: x.xml\n")};
  if (target == "nuscenes_table")
    return {FromString(R"([{"token": "a1", "timestamp": 1532402927647951, "scene_token": "s",)"
                       R"( "prev": "", "next": "b2", "data": {}, "anns": ["x", "y"]},)"
                       R"( {"token": "b2", "timestamp": 1532402928147847, "prev": "a1", "next": ""}])"),
            FromString(R"([{"token": "e", "translation": [411.3, 1180.9, 0.0],)"
                       R"( "rotation": [0.57, -0.0, 0.0, -0.82], "timestamp": 1}])"),
            FromString("[]")};
  throw std::invalid_argument("no fuzz target '" + target + "'");
}

}  // namespace mapunc::fuzz
