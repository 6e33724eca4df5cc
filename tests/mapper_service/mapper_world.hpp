// The mapper node's outside world in tests: the shipped configuration on a
// test's own domain, rendered JPEGs of the nuScenes rig, a bridge-like
// publisher with consumers of maps and health, and a node on its own thread.
#pragma once

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <array>
#include <chrono>
#include <functional>
#include <memory>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <thread>
#include <vector>

#include "dds/adapters.hpp"
#include "dds/topic_registry.hpp"
#include "mapper_service/mapper_node.hpp"
#include "mapping/ground_renderer.hpp"

namespace mapunc::mapper_service::testing {

using namespace std::chrono_literals;

inline MapperServiceConfig Config(int domain) {
  MapperServiceConfig c =
      LoadMapperServiceConfig(std::string(MAPUNC_SOURCE_DIR) + "/configs/mapper.yaml");
  c.dds.domain_id = domain;
  c.dds.profiles_file = std::string(MAPUNC_SOURCE_DIR) + "/configs/dds/localhost.xml";
  return c;
}

struct Jpegs {
  std::vector<std::vector<uint8_t>> data;
  Jpegs() {
    const auto scene = mapping::StraightRoad(7.0, {-3.5, 3.5}, false, 0.0);
    for (const auto& cal : mapping::NuScenesRig()) {
      std::vector<uint8_t> buf;
      cv::imencode(".jpg", mapping::RenderCamera(cal, scene, {0, 0, 0}, 3.0), buf,
                   {cv::IMWRITE_JPEG_QUALITY, 85});
      data.push_back(buf);
    }
  }
};
inline const Jpegs& Images() {
  static const Jpegs j;
  return j;
}

// The outside world: a bridge-like publisher and a consumer of maps and health.
struct World {
  dds::Participant p;
  std::array<std::unique_ptr<dds::Writer<msg::CameraImage>>, kNumCameras> cams;
  std::unique_ptr<dds::Writer<msg::CameraRig>> rig;
  std::unique_ptr<dds::Writer<msg::EgoState>> ego;
  dds::Inbox inbox;
  std::unique_ptr<dds::Reader<msg::ProbVectorMap>> maps;
  std::unique_ptr<dds::Reader<msg::ServiceHealth>> health;
  explicit World(const dds::DdsOptions& o) : p(o, "test-world") {
    for (int c = 0; c < kNumCameras; ++c)
      cams[c] = p.CreateWriter<msg::CameraImage>(dds::CameraImageTopic(kCameraChannels[c]));
    rig = p.CreateWriter<msg::CameraRig>(dds::kCameraRigTopic);
    ego = p.CreateWriter<msg::EgoState>(dds::kEgoStateTopic);
    maps = p.CreateReader<msg::ProbVectorMap>(dds::kMapTopic, &inbox, 64);
    health = p.CreateReader<msg::ServiceHealth>(dds::kHealthTopic, &inbox, 64);
    msg::CameraRig r;
    EXPECT_TRUE(dds::ToMsg(mapping::NuScenesRig(), 1, &r).ok());
    EXPECT_TRUE(rig->Write(r));
  }
  // What a `corrupt` camera sends instead of its image.
  std::vector<uint8_t> corrupt_bytes = std::vector<uint8_t>(20000, 0x5A);
  // The body's pitch at t (radians, nose down), recorded in the ego state's orientation.
  std::function<double(int64_t)> body_pitch = [](int64_t) { return 0.0; };
  // One tick at t: ego state then the cameras (each `corrupt` one gets garbage).
  std::vector<int64_t> Publish(int64_t t, const std::vector<int>& cameras, int corrupt = -1) {
    EgoState e;
    e.stamp_ns = t;
    e.pose.rotation = Eigen::AngleAxisd(body_pitch(t), Eigen::Vector3d::UnitY());
    msg::EgoState em;
    EXPECT_TRUE(dds::ToMsg(e, &em).ok());
    ego->Write(em);
    std::vector<int64_t> stamps;
    for (int c : cameras) {
      msg::CameraImage m;
      m.header().stamp_ns(t + 5'000'000LL * c);
      m.header().frame_id(std::string("camera:") + kCameraChannels[c]);
      m.camera_id(kCameraChannels[c]);
      m.encoding("jpeg");
      m.width_px(1600);
      m.height_px(900);
      if (c == corrupt)
        m.data(corrupt_bytes);
      else
        m.data(Images().data[c]);
      cams[c]->Write(m);
      if (c != corrupt) stamps.push_back(t + 5'000'000LL * c);
    }
    return stamps;
  }
};

struct RunningNode {
  MapperNode node;
  std::thread thread;
  explicit RunningNode(const MapperServiceConfig& c) : node(c), thread([this] { node.Run(); }) {}
  ~RunningNode() {
    node.Stop();
    thread.join();
  }
};

// Publishes ticks at 10 Hz for `seconds`, collecting maps and health.
inline void Drive(World& w, const std::vector<int>& cams, int corrupt, double seconds,
                  std::vector<msg::ProbVectorMap>* maps, std::vector<msg::ServiceHealth>* health,
                  std::vector<std::vector<int64_t>>* sent) {
  int64_t t = 1'700'000'000'000'000'000LL;
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < end) {
    sent->push_back(w.Publish(t, cams, corrupt));
    t += 100'000'000LL;
    const auto tick_end = std::chrono::steady_clock::now() + 100ms;
    while (std::chrono::steady_clock::now() < tick_end) {
      w.inbox.WaitFor(10ms);
      while (auto m = w.maps->Take()) maps->push_back(*m);
      while (auto h = w.health->Take())
        if (std::string(h->service().c_str()) == "mapunc-mapper") health->push_back(*h);
    }
  }
}

// The node has matched the world's camera writers and map reader.
inline bool NodeMatched(World& w) {
  return w.cams[0]->WaitForMatch(1, 5s) && w.maps->WaitForMatch(1, 5s);
}

// What one Drive of all six cameras collected.
struct Drove {
  std::vector<msg::ProbVectorMap> maps;
  std::vector<msg::ServiceHealth> health;
  std::vector<std::vector<int64_t>> sent;
};
inline Drove DriveAllCameras(World& w, double seconds) {
  Drove d;
  Drive(w, {0, 1, 2, 3, 4, 5}, -1, seconds, &d.maps, &d.health, &d.sent);
  return d;
}

}  // namespace mapunc::mapper_service::testing
