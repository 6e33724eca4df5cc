#include "run/soak_observer.hpp"

#include <vector>

#include "common/agent_types.hpp"
#include "common/camera_model.hpp"
#include "common/map_types.hpp"
#include "common/time.hpp"
#include "dds/adapters.hpp"
#include "dds/msg_text.hpp"
#include "dds/topic_registry.hpp"

namespace mapunc::run {
namespace {

constexpr size_t kQueue = 256;
constexpr size_t kTracksKept = 512;  // ~50 s of tracks at 10 Hz to match predictions with

}  // namespace

struct SoakObserver::Channels {
  std::vector<std::unique_ptr<dds::Reader<msg::CameraImage>>> cameras;
  std::unique_ptr<dds::Reader<msg::CameraRig>> rig;
  std::unique_ptr<dds::Reader<msg::EgoState>> ego;
  std::unique_ptr<dds::Reader<msg::TrackedObjects>> tracks;
  std::unique_ptr<dds::Reader<msg::ProbVectorMap>> map;
  std::unique_ptr<dds::Reader<msg::PredictedTrajectories>> predictions;
  std::unique_ptr<dds::Reader<msg::ServiceHealth>> health;
};

namespace {

// The run's participant settings, without shared memory (the profile's
// comment in configs/dds/localhost.xml says why).
dds::DdsOptions ObserverDds(const RunOptions& o) {
  dds::DdsOptions d = RunParticipantOptions(o);
  d.participant_profile = "mapunc_localhost_udp";
  return d;
}

}  // namespace

SoakObserver::SoakObserver(const RunOptions& o, SoakRecord* record)
    : record_(record),
      participant_(ObserverDds(o), "mapunc_soak"),
      ch_(std::make_unique<Channels>()),
      mono_to_wall_ns_(WallNowNs() - MonoNowNs()) {
  for (int c = 0; c < kNumCameras; ++c)
    ch_->cameras.push_back(participant_.CreateReader<msg::CameraImage>(
        dds::CameraImageTopic(kCameraChannels[c]), &inbox_, kQueue));
  ch_->rig = participant_.CreateReader<msg::CameraRig>(dds::kCameraRigTopic, &inbox_, kQueue);
  ch_->ego = participant_.CreateReader<msg::EgoState>(dds::kEgoStateTopic, &inbox_, kQueue);
  ch_->tracks = participant_.CreateReader<msg::TrackedObjects>(dds::kTracksTopic, &inbox_, kQueue);
  ch_->map = participant_.CreateReader<msg::ProbVectorMap>(dds::kMapTopic, &inbox_, kQueue);
  ch_->predictions = participant_.CreateReader<msg::PredictedTrajectories>(dds::kPredictionsTopic,
                                                                           &inbox_, kQueue);
  ch_->health = participant_.CreateReader<msg::ServiceHealth>(dds::kHealthTopic, &inbox_, kQueue);
  // Camera readers are best effort (configs/dds/localhost.xml): a gap there
  // is the profile working, not a loss. Every other reader is reliable.
  for (const auto& t : dds::AllTopics())
    record_->topics[t.name].reliable = t.qos_profile != "camera_image";
}

SoakObserver::~SoakObserver() = default;

void SoakObserver::Begin(int64_t t0_mono_ns) { t0_mono_ns_ = t0_mono_ns; }

template <class Reader, class OnSample>
void SoakObserver::Drain(Reader& reader, const std::string& topic, OnSample&& on_sample) {
  while (auto r = reader.TakeReceived()) {
    if (t0_mono_ns_ < 0) continue;  // start-up: not part of the soak
    const auto& h = r->sample.header();
    TopicEvent e;
    e.t_s = (r->receive_mono_ns - t0_mono_ns_) / 1e9;
    const int64_t receive_wall = r->receive_mono_ns + mono_to_wall_ns_;
    e.lost = seq_[topic].Gap(h.producer().to_string(), h.seq());
    e.late = receive_wall - h.publish_time_ns() > kLateMs * 1e6;
    record_->topics[topic].events.push_back(e);
    on_sample(r->sample, e.t_s, receive_wall);
  }
}

void SoakObserver::Poll(std::chrono::milliseconds timeout) {
  (void)inbox_.WaitFor(timeout);
  const auto nothing = [](const auto&, double, int64_t) {};
  for (int c = 0; c < kNumCameras; ++c)
    Drain(*ch_->cameras[c], dds::CameraImageTopic(kCameraChannels[c]), nothing);
  Drain(*ch_->rig, dds::kCameraRigTopic, nothing);
  Drain(*ch_->ego, dds::kEgoStateTopic, nothing);
  Drain(*ch_->tracks, dds::kTracksTopic, [this](const msg::TrackedObjects& m, double, int64_t) {
    // The oldest by arrival goes, not the smallest stamp: after a restarted
    // bridge the new stamps are the smallest and would go at once.
    const int64_t stamp = m.header().stamp_ns();
    if (tracks_published_.count(stamp) == 0) tracks_order_.push_back(stamp);
    tracks_published_[stamp] = m.header().publish_time_ns();
    while (tracks_order_.size() > kTracksKept) {
      tracks_published_.erase(tracks_order_.front());
      tracks_order_.pop_front();
    }
  });
  Drain(*ch_->map, dds::kMapTopic, [this](const msg::ProbVectorMap& m, double, int64_t) {
    VectorMap map;
    if (!dds::FromMsg(m, &map).ok()) ++violations_[dds::kMapTopic];
  });
  Drain(*ch_->predictions, dds::kPredictionsTopic,
        [this](const msg::PredictedTrajectories& m, double t_s, int64_t receive_wall) {
          PredictionSet set;
          if (!dds::FromMsg(m, &set).ok()) ++violations_[dds::kPredictionsTopic];
          record_->predictions.push_back({t_s, m.map_used()});
          const auto& in = m.header().input_stamps_ns();
          if (in.size() == 2) {
            const auto it = tracks_published_.find(in[1]);
            if (it != tracks_published_.end())
              record_->latency.push_back({t_s, (receive_wall - it->second) / 1e6});
          }
        });
  Drain(*ch_->health, dds::kHealthTopic, [this](const msg::ServiceHealth& m, double t_s, int64_t) {
    HealthEvent h;
    h.t_s = t_s;
    h.service = m.service().to_string();
    h.level = m.state() == msg::HEALTH_OK         ? HealthLevel::kOk
              : m.state() == msg::HEALTH_DEGRADED ? HealthLevel::kDegraded
                                                  : HealthLevel::kError;
    health_state_[h.service] = dds::HealthStateName(m.state());
    record_->health.push_back(std::move(h));
  });
}

uint64_t SoakObserver::Matched(const std::string& topic) const {
  if (topic == dds::kMapTopic) return ch_->map->Matched();
  if (topic == dds::kPredictionsTopic) return ch_->predictions->Matched();
  if (topic == dds::kTracksTopic) return ch_->tracks->Matched();
  return 0;
}

}  // namespace mapunc::run
