// Publishes recorded messages back onto DDS (`mapunc bag play`): one typed
// writer per registered topic, with the QoS of the topic's role (profile
// "<role>_writer"), each recorded CDR payload decoded as the topic's type and
// written. The writer renews header.publish_time_ns and header.seq (they
// describe this publication); stamps, producer and payload stay as recorded.
#pragma once

#include <chrono>
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "common/time.hpp"
#include "dds/participant.hpp"

namespace mapunc::dds {

struct PlayedTopicStats {
  std::string topic;
  uint64_t published = 0;
  uint64_t undecodable = 0;     // payload did not decode as the topic's type
  uint64_t write_failures = 0;  // DDS refused the write
  uint64_t matched = 0;         // readers matched now
  int64_t first_mono_ns = 0, last_mono_ns = 0;
  double RateHz() const { return MeanRateHz(published, first_mono_ns, last_mono_ns); }
};

class RecordingPlayer {
 public:
  /// Writers for `topics` (registered names); throws std::out_of_range for an
  /// unregistered one, DdsError when a writer cannot be created.
  RecordingPlayer(Participant& participant, const std::vector<std::string>& topics);
  ~RecordingPlayer();
  RecordingPlayer(const RecordingPlayer&) = delete;
  RecordingPlayer& operator=(const RecordingPlayer&) = delete;

  /// Decodes `cdr` as `topic`'s type and publishes it. False (and counted)
  /// when it does not decode or the write fails, or the topic is not played.
  bool Publish(const std::string& topic, const std::vector<uint8_t>& cdr);
  /// Waits until every writer has at least one matched reader; false on timeout.
  bool WaitForSubscribers(std::chrono::milliseconds timeout);
  /// Waits until matched reliable readers acknowledged everything written.
  void WaitForAcknowledgments(std::chrono::milliseconds timeout);
  std::vector<PlayedTopicStats> Stats() const;

  struct Channel;  // one typed writer (recording_player.cpp)

 private:
  std::map<std::string, std::unique_ptr<Channel>> channels_;
};

}  // namespace mapunc::dds
