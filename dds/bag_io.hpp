// Recordings of mapunc topics, typed: serializing IDL samples into a bag (the
// same CDR bytes, encapsulation header included, that travel on the wire),
// reading them back (for evaluation and for the bridge's replay), and a
// recorder that subscribes to registered topics and stores what arrives.
// The bag itself (recording/bag.hpp) knows bytes only.
#pragma once

#include <fastdds/rtps/common/SerializedPayload.h>

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "dds/msg_types.hpp"
#include "dds/participant.hpp"
#include "recording/bag.hpp"

namespace mapunc::dds {

// ---------------------------------------------------------------- CDR bytes

/// The serialized sample as a DataWriter would send it (encapsulation header
/// + plain CDR). Empty if serialization failed (e.g. a bound exceeded).
template <class T>
std::vector<uint8_t> SerializeSample(const T& sample) {
  typename PubSubTypeOf<T>::type type;
  auto* data = const_cast<T*>(&sample);  // the TopicDataType API is not const-correct
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(data)());
  if (!type.serialize(data, &payload)) return {};
  return std::vector<uint8_t>(payload.data, payload.data + payload.length);
}

/// Parses bytes written by SerializeSample or recorded from the wire. False
/// (and `out` unspecified) on malformed or truncated input.
template <class T>
[[nodiscard]] bool DeserializeSample(const std::vector<uint8_t>& bytes, T* out) {
  if (bytes.size() < 4) return false;
  typename PubSubTypeOf<T>::type type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<uint32_t>(bytes.size()));
  std::copy(bytes.begin(), bytes.end(), payload.data);
  payload.length = static_cast<uint32_t>(bytes.size());
  try {
    return type.deserialize(&payload, out);
  } catch (const std::exception&) {  // Fast CDR throws NotEnoughMemoryException
    return false;
  }
}

/// header.stamp_ns of a sample with a header, else 0.
template <class T>
int64_t SourceStampOf(const T& sample) {
  if constexpr (HasHeader<T>::value)
    return const_cast<T&>(sample).header().stamp_ns();
  else
    return 0;
}

// ---------------------------------------------------------------- typed bags

/// Registers `topic` (with its registry type) in the bag; throws
/// std::out_of_range for an unregistered topic.
void AddRegisteredTopic(BagWriter& bag, const std::string& topic);

/// Serializes and appends one sample received (or to be replayed) at
/// `receive_time_ns`. False if it could not be serialized or written.
template <class T>
[[nodiscard]] bool WriteSample(BagWriter& bag, const std::string& topic, const T& sample,
                               int64_t receive_time_ns) {
  BagMessage m;
  m.topic = topic;
  m.receive_time_ns = receive_time_ns;
  m.source_stamp_ns = SourceStampOf(sample);
  m.data = SerializeSample(sample);
  if (m.data.empty()) return false;
  return bag.Write(m);
}

/// Calls fn for every sample of `topic` that decodes as T, in receive-time
/// order; returns how many messages did not decode (reported, skipped).
template <class T>
int64_t ForEachSample(const BagReader& bag, const std::string& topic,
                      const std::function<void(const T& sample, const BagMessage& raw)>& fn) {
  int64_t bad = 0;
  T sample;
  bag.ForEach(topic, [&](const BagMessage& m) {
    if (DeserializeSample(m.data, &sample))
      fn(sample, m);
    else
      ++bad;
  });
  return bad;
}

/// All samples of `topic` as T (undecodable ones skipped; count in *bad).
template <class T>
std::vector<T> ReadSamples(const BagReader& bag, const std::string& topic, int64_t* bad = nullptr) {
  std::vector<T> out;
  const int64_t n =
      ForEachSample<T>(bag, topic, [&](const T& s, const BagMessage&) { out.push_back(s); });
  if (bad) *bad = n;
  return out;
}

// ---------------------------------------------------------------- live recording

struct RecordedTopicStats {
  std::string topic;
  uint64_t written = 0;             // stored in the bag
  uint64_t write_failures = 0;      // could not be serialized or stored
  uint64_t received = 0;            // reader: samples taken from DDS
  uint64_t dropped_queue_full = 0;  // reader: overwritten before the recorder drained them
  uint64_t samples_lost = 0;        // reader: lost in transport (reliable topics: 0 expected)
  uint64_t deadline_misses = 0;
  uint64_t matched = 0;             // writers matched now
  int64_t first_receive_ns = 0;     // wall clock of the first and last stored sample
  int64_t last_receive_ns = 0;
  /// (n - 1) / (last - first), 0 with fewer than two samples.
  double RateHz() const {
    return written >= 2 && last_receive_ns > first_receive_ns
               ? (written - 1) * 1e9 / static_cast<double>(last_receive_ns - first_receive_ns)
               : 0.0;
  }
};

/// Subscribes to registered topics and stores every sample into a bag with
/// its topic, type, receive time (wall clock) and header stamp. Poll() from
/// the recording thread drains what arrived; nothing is written in Fast DDS
/// threads. Throws DdsError / std::out_of_range at construction for an
/// unknown topic.
class BagRecorder {
 public:
  BagRecorder(Participant& participant, BagWriter& bag, const std::vector<std::string>& topics,
              size_t queue_capacity = 512);
  ~BagRecorder();
  BagRecorder(const BagRecorder&) = delete;
  BagRecorder& operator=(const BagRecorder&) = delete;

  /// Waits up to `timeout` for data, then stores everything queued. Returns
  /// the number of samples stored.
  size_t Poll(std::chrono::milliseconds timeout);
  std::vector<RecordedTopicStats> Stats() const;

  struct Channel;  // one reader per topic (bag_io.cpp)

 private:
  BagWriter& bag_;
  Inbox inbox_;
  std::vector<std::unique_ptr<Channel>> channels_;
  int64_t mono_to_wall_ns_ = 0;  // wall = mono + offset, fixed at start
};

}  // namespace mapunc::dds
