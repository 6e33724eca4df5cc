#include "run/recording_readback.hpp"

#include <algorithm>
#include <cmath>
#include <functional>

#include "common/camera_model.hpp"
#include "dds/bag_io.hpp"
#include "dds/msg_text.hpp"
#include "dds/topic_registry.hpp"

namespace mapunc::run {
namespace {

template <class T>
void CollectArrivals(const BagReader& bag, const std::string& topic, RecordedTraffic* r,
                     const std::function<void(const T&, const BagMessage&)>& more = nullptr) {
  r->undecodable[topic] += dds::ForEachSample<T>(bag, topic, [&](const T& s, const BagMessage& m) {
    auto& h = const_cast<T&>(s).header();
    r->arrivals[topic].push_back({m.receive_time_ns, h.producer().to_string(), h.seq()});
    if (more) more(s, m);
  });
}

}  // namespace

RecordedTraffic ReadRecordedTraffic(const BagReader& bag,
                                    const std::vector<CameraArrival>& cameras) {
  RecordedTraffic r;
  CollectArrivals<msg::ProbVectorMap>(
      bag, dds::kMapTopic, &r, [&](const msg::ProbVectorMap& m, const BagMessage&) {
        r.latency.map_inputs[m.header().stamp_ns()] = m.header().input_stamps_ns();
        r.latency.map_publish_ns[m.header().stamp_ns()] = m.header().publish_time_ns();
      });
  CollectArrivals<msg::PredictedTrajectories>(
      bag, dds::kPredictionsTopic, &r,
      [&](const msg::PredictedTrajectories& p, const BagMessage& m) {
        const auto& in = p.header().input_stamps_ns();
        const int64_t map_stamp = p.map_used() && !in.empty() ? in[0] : 0;
        const int64_t tracks_stamp = in.size() >= 2 ? in[1] : p.header().stamp_ns();
        r.latency.predictions.push_back({m.receive_time_ns, map_stamp});
        r.predictions.push_back({p.header().stamp_ns(), map_stamp, tracks_stamp});
      });
  CollectArrivals<msg::TrackedObjects>(bag, dds::kTracksTopic, &r);
  CollectArrivals<msg::EgoState>(bag, dds::kEgoStateTopic, &r);
  CollectArrivals<msg::ServiceHealth>(
      bag, dds::kHealthTopic, &r, [&](const msg::ServiceHealth& h, const BagMessage&) {
        const std::string svc = h.service().to_string();
        if (std::isfinite(h.latency_p50_ms()) && h.latency_p50_ms() > 0.0f)
          r.health_latency[svc].push_back(
              {h.outputs_published(), h.latency_p50_ms(), h.latency_p99_ms()});
        ++r.health_states[svc][dds::HealthStateName(h.state())];
        if (h.last_error().size() > 0) r.health_last_error[svc] = h.last_error().to_string();
      });
  for (const auto& c : cameras) {
    auto [it, fresh] = r.latency.camera_publish_ns.emplace(c.stamp_ns, c.publish_ns);
    if (!fresh) it->second = std::min(it->second, c.publish_ns);
    r.arrivals[dds::CameraImageTopic(kCameraChannels[c.channel])].push_back(
        {c.receive_ns, c.producer, c.seq});
  }
  return r;
}

}  // namespace mapunc::run
