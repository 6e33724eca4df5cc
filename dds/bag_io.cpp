#include "dds/bag_io.hpp"

#include <stdexcept>

#include "common/log.hpp"
#include "common/time.hpp"
#include "dds/topic_registry.hpp"

namespace mapunc::dds {

void AddRegisteredTopic(BagWriter& bag, const std::string& topic) {
  const TopicInfo& info = FindTopic(topic);
  bag.AddTopic(info.name, info.type_name);
}

// One subscription: drains its reader into the bag.
struct BagRecorder::Channel {
  virtual ~Channel() = default;
  virtual size_t Drain(BagWriter& bag, int64_t mono_to_wall_ns) = 0;
  virtual EndpointStats ReaderStats() const = 0;
  std::string topic;
  uint64_t written = 0;
  uint64_t write_failures = 0;
  int64_t first_receive_ns = 0;
  int64_t last_receive_ns = 0;
  void Stored(int64_t t) {
    if (written++ == 0) first_receive_ns = t;
    last_receive_ns = t;
  }
};

namespace {

template <class T>
struct TypedChannel : BagRecorder::Channel {
  std::unique_ptr<Reader<T>> reader;

  size_t Drain(BagWriter& bag, int64_t mono_to_wall_ns) override {
    size_t n = 0;
    while (auto r = reader->TakeReceived()) {
      const int64_t t = r->receive_mono_ns + mono_to_wall_ns;
      if (WriteSample(bag, topic, r->sample, t)) {
        Stored(t);
        ++n;
      } else {
        ++write_failures;
      }
    }
    return n;
  }
  EndpointStats ReaderStats() const override { return reader->Stats(); }
};

template <class T>
std::unique_ptr<BagRecorder::Channel> MakeChannel(Participant& p, const std::string& topic,
                                                  Inbox* inbox, size_t capacity) {
  auto c = std::make_unique<TypedChannel<T>>();
  c->topic = topic;
  c->reader = p.CreateReader<T>(topic, inbox, capacity);
  return c;
}

std::unique_ptr<BagRecorder::Channel> ChannelFor(Participant& p, const TopicInfo& info,
                                                 Inbox* inbox, size_t capacity) {
  const std::string& t = info.type_name;
  if (t == "mapunc::msg::CameraImage")
    return MakeChannel<msg::CameraImage>(p, info.name, inbox, capacity);
  if (t == "mapunc::msg::CameraRig")
    return MakeChannel<msg::CameraRig>(p, info.name, inbox, capacity);
  if (t == "mapunc::msg::EgoState")
    return MakeChannel<msg::EgoState>(p, info.name, inbox, capacity);
  if (t == "mapunc::msg::TrackedObjects")
    return MakeChannel<msg::TrackedObjects>(p, info.name, inbox, capacity);
  if (t == "mapunc::msg::ProbVectorMap")
    return MakeChannel<msg::ProbVectorMap>(p, info.name, inbox, capacity);
  if (t == "mapunc::msg::PredictedTrajectories")
    return MakeChannel<msg::PredictedTrajectories>(p, info.name, inbox, capacity);
  if (t == "mapunc::msg::ServiceHealth")
    return MakeChannel<msg::ServiceHealth>(p, info.name, inbox, capacity);
  throw DdsError("recorder: topic '" + info.name + "' has type '" + t +
                 "' that the recorder does not know");
}

}  // namespace

BagRecorder::BagRecorder(Participant& participant, BagWriter& bag,
                         const std::vector<std::string>& topics, size_t queue_capacity)
    : bag_(bag), mono_to_wall_ns_(WallNowNs() - MonoNowNs()) {
  for (const auto& name : topics) {
    const TopicInfo& info = FindTopic(name);
    bag_.AddTopic(info.name, info.type_name);
    channels_.push_back(ChannelFor(participant, info, &inbox_, queue_capacity));
  }
}

BagRecorder::~BagRecorder() {
  // Keep what is still queued.
  for (auto& c : channels_) c->Drain(bag_, mono_to_wall_ns_);
  bag_.Flush();
}

size_t BagRecorder::Poll(std::chrono::milliseconds timeout) {
  inbox_.WaitFor(timeout);
  size_t n = 0;
  for (auto& c : channels_) n += c->Drain(bag_, mono_to_wall_ns_);
  return n;
}

std::vector<RecordedTopicStats> BagRecorder::Stats() const {
  std::vector<RecordedTopicStats> out;
  for (const auto& c : channels_) {
    const EndpointStats s = c->ReaderStats();
    RecordedTopicStats r;
    r.topic = c->topic;
    r.written = c->written;
    r.write_failures = c->write_failures;
    r.received = s.received;
    r.dropped_queue_full = s.dropped_queue_full;
    r.samples_lost = s.samples_lost;
    r.deadline_misses = s.deadline_misses;
    r.matched = s.matched;
    r.first_receive_ns = c->first_receive_ns;
    r.last_receive_ns = c->last_receive_ns;
    out.push_back(std::move(r));
  }
  return out;
}

}  // namespace mapunc::dds
