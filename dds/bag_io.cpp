#include "dds/bag_io.hpp"

#include <stdexcept>

#include "common/log.hpp"
#include "common/time.hpp"
#include "dds/topic_registry.hpp"
#include "dds/type_dispatch.hpp"

namespace mapunc::dds {

void AddRegisteredTopic(BagWriter& bag, const std::string& topic) {
  const TopicInfo& info = FindTopic(topic);
  bag.AddTopic(info.name, info.type_name);
}

// One subscription: drains its reader into the bag (and the MCAP file).
struct BagRecorder::Channel {
  virtual ~Channel() = default;
  virtual size_t Drain(BagWriter& bag, McapRecording* mcap, int64_t mono_to_wall_ns) = 0;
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

  size_t Drain(BagWriter& bag, McapRecording* mcap, int64_t mono_to_wall_ns) override {
    size_t n = 0;
    BagMessage m;
    m.topic = topic;
    while (auto r = reader->TakeReceived()) {
      m.receive_time_ns = r->receive_mono_ns + mono_to_wall_ns;
      m.source_stamp_ns = SourceStampOf(r->sample);
      m.data = SerializeSample(r->sample);
      // The bag is the project's own record (evaluation reads it): it decides what was stored.
      const bool stored = !m.data.empty() && bag.Write(m);
      if (stored && mcap && !mcap->Write(topic, m.receive_time_ns, r->source_timestamp_ns, m.data))
        ++write_failures;
      if (stored) {
        Stored(m.receive_time_ns);
        ++n;
      } else {
        ++write_failures;
      }
    }
    return n;
  }
  EndpointStats ReaderStats() const override { return reader->Stats(); }
};

std::unique_ptr<BagRecorder::Channel> ChannelFor(Participant& p, const TopicInfo& info,
                                                 Inbox* inbox, size_t capacity) {
  return WithTopicType(info.type_name, [&](auto tag) -> std::unique_ptr<BagRecorder::Channel> {
    using T = typename decltype(tag)::type;
    auto c = std::make_unique<TypedChannel<T>>();
    c->topic = info.name;
    c->reader = p.CreateReader<T>(info.name, inbox, capacity);
    return c;
  });
}

}  // namespace

BagRecorder::BagRecorder(Participant& participant, BagWriter& bag,
                         const std::vector<std::string>& topics, size_t queue_capacity,
                         McapRecording* mcap)
    : bag_(bag), mcap_(mcap), mono_to_wall_ns_(WallNowNs() - MonoNowNs()) {
  for (const auto& name : topics) {
    const TopicInfo& info = FindTopic(name);
    const OfferedQos qos = DescribeOfferedQos(participant, info);
    bag_.AddTopic(info.name, info.type_name, qos.yaml);
    if (mcap_) mcap_->AddTopic(info, qos);
    channels_.push_back(ChannelFor(participant, info, &inbox_, queue_capacity));
  }
}

BagRecorder::~BagRecorder() {
  // Keep what is still queued.
  for (auto& c : channels_) c->Drain(bag_, mcap_, mono_to_wall_ns_);
  bag_.Flush();
  if (mcap_) mcap_->Flush();
}

size_t BagRecorder::Poll(std::chrono::milliseconds timeout) {
  inbox_.WaitFor(timeout);
  size_t n = 0;
  for (auto& c : channels_) n += c->Drain(bag_, mcap_, mono_to_wall_ns_);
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
