// Type-erased access to any registered topic, for the topic tools: a reader
// that reports arrival times (and, on request, the sample as text), and a
// publisher of synthetic but contract-valid samples of the topic's type.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "dds/msg_types.hpp"
#include "dds/participant.hpp"

namespace mapunc::dds {

struct ProbeSample {
  int64_t receive_mono_ns = 0;
  int64_t source_timestamp_ns = 0;
  int64_t stamp_ns = 0;  // header.stamp_ns
  uint32_t seq = 0;      // header.seq
  std::string producer;  // header.producer
  size_t cdr_bytes = 0;  // serialized size (with_text only)
  std::string text;      // ToText(sample) (with_text only)
};

class TopicProbe {
 public:
  /// Subscribes to a registered topic with its role's reader profile. Throws
  /// DdsError for an unregistered topic. `inbox` may be null.
  static std::unique_ptr<TopicProbe> Create(Participant& participant, const std::string& topic,
                                            Inbox* inbox, bool with_text);
  virtual ~TopicProbe() = default;
  virtual std::optional<ProbeSample> Take() = 0;
  virtual EndpointStats Stats() const = 0;
  virtual size_t Matched() const = 0;
};

class SyntheticPublisher {
 public:
  /// A writer on a registered topic that publishes made-up samples of its type
  /// (valid for the adapters: frames, bounds, probabilities). Throws DdsError.
  static std::unique_ptr<SyntheticPublisher> Create(Participant& participant,
                                                    const std::string& topic);
  virtual ~SyntheticPublisher() = default;
  /// Publishes sample number `index`; false if Fast DDS refused it.
  virtual bool Publish(uint32_t index) = 0;
  virtual EndpointStats Stats() const = 0;
  virtual size_t Matched() const = 0;
};

/// Made-up valid samples (what SyntheticPublisher sends), number `index`, of
/// `topic` (camera images take their channel from it); stamped now.
void FillSynthetic(msg::CameraRig& m, uint32_t index, const std::string& topic);
void FillSynthetic(msg::CameraImage& m, uint32_t index, const std::string& topic);
void FillSynthetic(msg::EgoState& m, uint32_t index, const std::string& topic);
void FillSynthetic(msg::TrackedObjects& m, uint32_t index, const std::string& topic);
void FillSynthetic(msg::ProbVectorMap& m, uint32_t index, const std::string& topic);
void FillSynthetic(msg::PredictedTrajectories& m, uint32_t index, const std::string& topic);
void FillSynthetic(msg::ServiceHealth& m, uint32_t index, const std::string& topic);

}  // namespace mapunc::dds
