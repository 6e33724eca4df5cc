// Recordings of mapunc topics, typed: serializing IDL samples into a bag (the
// same CDR bytes, encapsulation header included, that travel on the wire),
// reading them back (for evaluation and for the bridge's replay), and a
// recorder that subscribes to registered topics and stores what arrives.
// The bag itself (recording/bag.hpp) knows bytes only.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "common/agent_types.hpp"
#include "common/map_types.hpp"
#include "common/time.hpp"
#include "dds/adapters.hpp"
#include "dds/cdr_codec.hpp"
#include "dds/mcap_recording.hpp"
#include "dds/msg_types.hpp"
#include "dds/participant.hpp"
#include "dds/topic_registry.hpp"
#include "recording/bag.hpp"

namespace mapunc::dds {

// ---------------------------------------------------------------- CDR bytes

/// The serialized sample as a DataWriter sends it (dds/cdr_codec.hpp). Empty
/// if serialization failed (e.g. a bound exceeded).
template <class T>
std::vector<uint8_t> SerializeSample(const T& sample) {
  return SerializeCdr(sample);
}

/// Parses recorded bytes. False (and `out` unspecified) on malformed or
/// truncated input.
template <class T>
[[nodiscard]] bool DeserializeSample(const std::vector<uint8_t>& bytes, T* out) {
  return DeserializeCdr(bytes, *out);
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

// ---------------------------------------------------------------- core types

/// What reading converted samples met: decoded, not decodable as CDR, or
/// rejected by the adapter (dds/adapters.hpp) with the first reason.
struct ReadCounts {
  int64_t converted = 0;
  int64_t undecodable = 0;
  int64_t rejected = 0;
  std::string first_error;
};

/// Every sample of `topic` decoded as Msg and converted with FromMsg into
/// Core, in receive-time order; bad ones are counted and skipped.
template <class Msg, class Core>
std::vector<Core> ReadConverted(const BagReader& bag, const std::string& topic,
                                ReadCounts* counts = nullptr) {
  ReadCounts local;
  ReadCounts& c = counts ? *counts : local;
  std::vector<Core> out;
  c.undecodable += ForEachSample<Msg>(bag, topic, [&](const Msg& m, const BagMessage&) {
    Core core;
    const Status st = FromMsg(m, &core);
    if (st.ok()) {
      out.push_back(std::move(core));
      ++c.converted;
    } else {
      if (c.rejected++ == 0) c.first_error = st.error();
    }
  });
  return out;
}

/// Maps, predictions, tracks and ego states of a recording, as core types.
inline std::vector<VectorMap> ReadMaps(const BagReader& bag, const std::string& topic = kMapTopic,
                                       ReadCounts* counts = nullptr) {
  return ReadConverted<msg::ProbVectorMap, VectorMap>(bag, topic, counts);
}
inline std::vector<PredictionSet> ReadPredictions(const BagReader& bag,
                                                  const std::string& topic = kPredictionsTopic,
                                                  ReadCounts* counts = nullptr) {
  return ReadConverted<msg::PredictedTrajectories, PredictionSet>(bag, topic, counts);
}
inline std::vector<TrackedObjects> ReadTracks(const BagReader& bag,
                                              const std::string& topic = kTracksTopic,
                                              ReadCounts* counts = nullptr) {
  return ReadConverted<msg::TrackedObjects, TrackedObjects>(bag, topic, counts);
}
inline std::vector<EgoState> ReadEgoStates(const BagReader& bag,
                                           const std::string& topic = kEgoStateTopic,
                                           ReadCounts* counts = nullptr) {
  return ReadConverted<msg::EgoState, EgoState>(bag, topic, counts);
}

/// Appends a core map / prediction set (converted with ToMsg) as received at
/// `receive_time_ns`; the bag must have the topic (AddRegisteredTopic). The
/// Status names what could not be converted or stored.
inline Status WriteMap(BagWriter& bag, const VectorMap& map, int64_t receive_time_ns,
                       const std::string& topic = kMapTopic) {
  msg::ProbVectorMap m;
  if (Status st = ToMsg(map, true, &m); !st.ok()) return st;
  if (!WriteSample(bag, topic, m, receive_time_ns)) return Status::Error(topic, "not stored");
  return Status::Ok();
}
inline Status WritePredictions(BagWriter& bag, const PredictionSet& set, bool map_uncertainty_used,
                               int64_t receive_time_ns,
                               const std::string& topic = kPredictionsTopic) {
  msg::PredictedTrajectories m;
  if (Status st = ToMsg(set, map_uncertainty_used, &m); !st.ok()) return st;
  if (!WriteSample(bag, topic, m, receive_time_ns)) return Status::Error(topic, "not stored");
  return Status::Ok();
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
  uint64_t matched = 0;          // writers matched now
  int64_t first_receive_ns = 0;  // wall clock of the first and last stored sample
  int64_t last_receive_ns = 0;
  /// (n - 1) / (last - first), 0 with fewer than two samples.
  double RateHz() const { return MeanRateHz(written, first_receive_ns, last_receive_ns); }
};

/// Subscribes to registered topics and stores every sample into a bag with
/// its topic, type, writer QoS, receive time (wall clock) and header stamp,
/// and, when `mcap` is given, the same bytes into that MCAP file too. Poll()
/// from the recording thread drains what arrived; nothing is written in Fast
/// DDS threads. Throws DdsError / std::out_of_range at construction for an
/// unknown topic.
class BagRecorder {
 public:
  BagRecorder(Participant& participant, BagWriter& bag, const std::vector<std::string>& topics,
              size_t queue_capacity = 512, McapRecording* mcap = nullptr);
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
  McapRecording* mcap_;
  Inbox inbox_;
  std::vector<std::unique_ptr<Channel>> channels_;
  int64_t mono_to_wall_ns_ = 0;  // wall = mono + offset, fixed at start
};

}  // namespace mapunc::dds
