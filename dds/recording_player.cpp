#include "dds/recording_player.hpp"

#include "common/time.hpp"
#include "dds/cdr_codec.hpp"
#include "dds/topic_registry.hpp"
#include "dds/type_dispatch.hpp"

namespace mapunc::dds {

struct RecordingPlayer::Channel {
  virtual ~Channel() = default;
  virtual bool Publish(const std::vector<uint8_t>& cdr) = 0;
  virtual size_t Matched() const = 0;
  virtual bool WaitForMatch(std::chrono::milliseconds timeout) = 0;
  virtual void WaitForAcknowledgments(std::chrono::nanoseconds timeout) = 0;
  PlayedTopicStats stats;
};

namespace {

template <class T>
struct TypedChannel : RecordingPlayer::Channel {
  std::unique_ptr<Writer<T>> writer;
  T sample;

  bool Publish(const std::vector<uint8_t>& cdr) override {
    if (!DeserializeCdr(cdr, sample)) {
      ++stats.undecodable;
      return false;
    }
    if (!writer->Write(sample)) {
      ++stats.write_failures;
      return false;
    }
    const int64_t now = MonoNowNs();
    if (stats.published++ == 0) stats.first_mono_ns = now;
    stats.last_mono_ns = now;
    return true;
  }
  size_t Matched() const override { return writer->Matched(); }
  bool WaitForMatch(std::chrono::milliseconds timeout) override {
    return writer->WaitForMatch(1, timeout);
  }
  void WaitForAcknowledgments(std::chrono::nanoseconds timeout) override {
    writer->WaitForAcknowledgments(timeout);
  }
};

}  // namespace

RecordingPlayer::RecordingPlayer(Participant& participant, const std::vector<std::string>& topics) {
  for (const auto& name : topics) {
    const TopicInfo& info = FindTopic(name);
    if (channels_.count(info.name)) continue;
    channels_[info.name] = WithTopicType(info.type_name, [&](auto tag) -> std::unique_ptr<Channel> {
      using T = typename decltype(tag)::type;
      auto c = std::make_unique<TypedChannel<T>>();
      c->writer = participant.CreateWriter<T>(info.name);
      c->stats.topic = info.name;
      return c;
    });
  }
}

RecordingPlayer::~RecordingPlayer() = default;

bool RecordingPlayer::Publish(const std::string& topic, const std::vector<uint8_t>& cdr) {
  auto it = channels_.find(topic);
  return it != channels_.end() && it->second->Publish(cdr);
}

bool RecordingPlayer::WaitForSubscribers(std::chrono::milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  for (auto& [name, c] : channels_) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        end - std::chrono::steady_clock::now());
    if (left.count() <= 0 || !c->WaitForMatch(left)) return false;
  }
  return true;
}

void RecordingPlayer::WaitForAcknowledgments(std::chrono::milliseconds timeout) {
  for (auto& [name, c] : channels_) c->WaitForAcknowledgments(timeout);
}

std::vector<PlayedTopicStats> RecordingPlayer::Stats() const {
  std::vector<PlayedTopicStats> out;
  for (const auto& [name, c] : channels_) {
    PlayedTopicStats s = c->stats;
    s.matched = c->Matched();
    out.push_back(std::move(s));
  }
  return out;
}

}  // namespace mapunc::dds
