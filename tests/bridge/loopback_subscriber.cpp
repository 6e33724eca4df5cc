// Test helper process: subscribes to everything mapunc-bridge publishes,
// answers each tracks message on mapunc/predictions (so the bridge can run in
// lockstep), and writes what it received as JSON when the stream goes quiet.
//   bridge_loopback_subscriber --domain-id N --out FILE [--idle-s S] [--max-s S]
#include <cstdio>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>

#include "common/args.hpp"
#include "common/camera_model.hpp"
#include "common/time.hpp"
#include "dds/adapters.hpp"
#include "dds/participant.hpp"
#include "dds/topic_registry.hpp"

using namespace mapunc;

int main(int argc, char** argv) {
  const Args args(argc, argv, {"domain-id", "out", "idle-s", "max-s"}, {});
  if (args.Help()) {
    std::printf(
        "usage: bridge_loopback_subscriber --domain-id N --out FILE [--idle-s S] [--max-s S]\n"
        "Test helper: receives everything mapunc-bridge publishes, answers each tracks message on\n"
        "mapunc/predictions, and writes what it got as JSON once nothing arrived for --idle-s.\n");
    return 0;
  }
  dds::DdsOptions o = dds::LocalDdsOptions();
  o.domain_id = args.Int("domain-id", 20);
  const double idle_s = args.Double("idle-s", 3.0), max_s = args.Double("max-s", 120.0);
  dds::Participant p(o, "bridge-loopback-sub");
  dds::Inbox inbox;
  std::vector<std::unique_ptr<dds::Reader<msg::CameraImage>>> images;
  for (const char* ch : kCameraChannels)
    images.push_back(p.CreateReader<msg::CameraImage>(dds::CameraImageTopic(ch), &inbox, 256));
  auto rig = p.CreateReader<msg::CameraRig>(dds::kCameraRigTopic, &inbox, 16);
  auto ego = p.CreateReader<msg::EgoState>(dds::kEgoStateTopic, &inbox, 256);
  auto tracks = p.CreateReader<msg::TrackedObjects>(dds::kTracksTopic, &inbox, 256);
  auto map = p.CreateReader<msg::ProbVectorMap>(dds::kMapTopic, &inbox, 256);
  auto health = p.CreateReader<msg::ServiceHealth>(dds::kHealthTopic, &inbox, 64);
  auto answer = p.CreateWriter<msg::PredictedTrajectories>(dds::kPredictionsTopic);
  std::printf("ready\n");
  std::fflush(stdout);

  nlohmann::json out;
  out["images"] = nlohmann::json::object();
  out["ego"] = nlohmann::json::array();
  out["tracks"] = nlohmann::json::array();
  out["maps"] = nlohmann::json::array();
  out["rig"] = nlohmann::json::array();  // the cameras of the latest rig
  out["rig_messages"] = 0;
  out["health"] = nlohmann::json::array();
  const int64_t start = MonoNowNs();
  int64_t last = 0;
  for (;;) {
    const bool any = inbox.WaitFor(std::chrono::milliseconds(50));
    bool got = false;
    for (auto& r : images)
      while (auto m = r->Take()) {
        got = true;
        const auto& d = m->data();
        out["images"][m->camera_id().c_str()].push_back(
            {{"stamp_ns", m->header().stamp_ns()},
             {"bytes", d.size()},
             {"head", d.size() >= 2 ? d[0] * 256 + d[1] : -1},
             {"tail", d.size() >= 2 ? d[d.size() - 2] * 256 + d[d.size() - 1] : -1},
             {"encoding", m->encoding().c_str()},
             {"width", m->width_px()},
             {"height", m->height_px()},
             {"frame_id", m->header().frame_id().c_str()}});
      }
    while (auto m = rig->Take()) {
      got = true;
      std::vector<CameraCalibration> cams;
      if (!dds::FromMsg(*m, &cams).ok()) continue;
      out["rig_messages"] = out["rig_messages"].get<int>() + 1;
      out["rig"] = nlohmann::json::array();
      for (const auto& c : cams)
        out["rig"].push_back({{"channel", c.channel}, {"fx", c.fx}, {"width", c.width}});
    }
    while (auto m = ego->Take()) {
      got = true;
      EgoState e;
      if (!dds::FromMsg(*m, &e).ok()) continue;
      out["ego"].push_back({{"stamp_ns", e.stamp_ns},
                            {"x", e.pose.translation.x()},
                            {"y", e.pose.translation.y()},
                            {"vx", e.vx_mps},
                            {"vy", e.vy_mps}});
    }
    while (auto m = tracks->Take()) {
      got = true;
      TrackedObjects t;
      if (!dds::FromMsg(*m, &t).ok()) continue;
      nlohmann::json ids = nlohmann::json::array();
      for (const auto& a : t.agents) ids.push_back({a.id, a.x_m, a.y_m});
      out["tracks"].push_back({{"stamp_ns", t.stamp_ns}, {"agents", ids}});
      PredictionSet ps;
      ps.stamp_ns = t.stamp_ns;
      ps.tracks_stamp_ns = t.stamp_ns;
      msg::PredictedTrajectories reply;
      if (dds::ToMsg(ps, false, &reply).ok()) answer->Write(reply);
    }
    while (auto m = health->Take()) {
      out["health"].push_back(
          {{"service", m->service().c_str()}, {"state", static_cast<int>(m->state())}});
    }
    while (auto m = map->Take()) {
      got = true;
      out["maps"].push_back(
          {{"stamp_ns", m->header().stamp_ns()}, {"elements", m->elements().size()}});
    }
    const int64_t now = MonoNowNs();
    if (got) last = now;
    (void)any;
    if (last > 0 && now - last > static_cast<int64_t>(idle_s * 1e9)) break;
    if (now - start > static_cast<int64_t>(max_s * 1e9)) break;
  }
  std::ofstream(args.Get("out")) << out.dump();
  std::printf("done\n");
  return 0;
}
