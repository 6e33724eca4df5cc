// The one DDS wrapper: an RAII participant created from a named Fast DDS XML
// profile, typed writers and readers whose QoS comes from the profiles of the
// topic's role ("<role>_writer" / "<role>_reader", see dds/topic_registry.hpp).
//
// Readers take samples in Fast DDS's listener thread, push them into a small
// bounded queue and notify an Inbox; the service's own thread waits on the
// Inbox and calls Take(). No user work runs in Fast DDS threads. QoS events
// (deadline missed, liveliness changed, sample lost/rejected, incompatible QoS)
// are counted in EndpointStats, never thrown.
//
// Lifetime: writers and readers keep their participant's entities alive, so
// they may be destroyed before or after the Participant object.
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>

#include "common/time.hpp"
#include "dds/dds_options.hpp"
#include "dds/cdr_bounds.hpp"
#include "dds/msg_types.hpp"
#include "dds/topic_registry.hpp"

// Fast DDS types are only forward-declared here: DataReader.hpp declares a
// global ::dds namespace that would clash with mapunc::dds in user code.
namespace eprosima::fastdds::dds {
class DomainParticipant;
class DataReader;
class TopicDataType;
}  // namespace eprosima::fastdds::dds

namespace mapunc::dds {

/// Set-up failures (bad profiles file, unknown profile, unregistered topic,
/// type mismatch). Thrown only while creating entities, i.e. at startup.
class DdsError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Counters of one writer or reader. Fields that do not apply stay 0.
struct EndpointStats {
  uint64_t published = 0;           // writer: samples written
  uint64_t write_failures = 0;      // writer: write() refused (e.g. too large)
  uint64_t received = 0;            // reader: valid samples taken
  uint64_t matched = 0;             // remote endpoints matched now
  uint64_t deadline_misses = 0;     // reader: requested deadline; writer: offered deadline
  uint64_t liveliness_changes = 0;  // reader: liveliness changed events; writer: liveliness lost
  uint64_t alive_writers = 0;       // reader: matched writers currently alive
  uint64_t samples_lost = 0;        // reader
  uint64_t samples_rejected = 0;    // reader: refused for lack of resources
  uint64_t incompatible_qos = 0;    // offered/requested incompatible QoS events
  uint64_t dropped_queue_full = 0;  // reader: oldest queued sample dropped for a newer one
};

/// Readers notify; the service thread waits. Several readers may share one.
class Inbox {
 public:
  void Notify() {
    {
      std::lock_guard<std::mutex> lock(mu_);
      ++pending_;
    }
    cv_.notify_all();
  }
  /// True if notified since the last call (clears the notification); false on timeout.
  template <class Rep, class Period>
  bool WaitFor(std::chrono::duration<Rep, Period> timeout) {
    std::unique_lock<std::mutex> lock(mu_);
    const bool notified = cv_.wait_for(lock, timeout, [this] { return pending_ > 0; });
    pending_ = 0;
    return notified;
  }

 private:
  std::mutex mu_;
  std::condition_variable cv_;
  uint64_t pending_ = 0;
};

/// A sample with when it arrived (this process's monotonic clock) and when the
/// writer wrote it (source timestamp, wall clock ns).
template <class T>
struct Received {
  T sample;
  int64_t receive_mono_ns = 0;
  int64_t source_timestamp_ns = 0;
};

namespace detail {

struct ParticipantCore;  // defined in participant.cpp

struct Counters {
  std::atomic<uint64_t> published{0}, write_failures{0}, received{0}, matched{0},
      deadline_misses{0}, liveliness_changes{0}, alive_writers{0}, samples_lost{0},
      samples_rejected{0}, incompatible_qos{0}, dropped_queue_full{0};
  EndpointStats Snapshot() const;
};

/// Current match count with a way to wait for it.
class MatchWaiter {
 public:
  void Set(size_t n);
  size_t Get() const;
  bool WaitFor(size_t n, std::chrono::milliseconds timeout);

 private:
  mutable std::mutex mu_;
  std::condition_variable cv_;
  size_t matched_ = 0;
};

// A created DataWriter or DataReader with its listener (participant.cpp).
struct Endpoint;
struct EndpointDeleter {
  void operator()(Endpoint* e) const;
};
using EndpointPtr = std::unique_ptr<Endpoint, EndpointDeleter>;
using NativeReader = eprosima::fastdds::dds::DataReader;

// Create entities with the topic's role profile; throw DdsError with context.
// `type` is a new TopicDataType, owned from then on.
EndpointPtr CreateWriterEndpoint(const std::shared_ptr<ParticipantCore>& core,
                                 const TopicInfo& topic,
                                 eprosima::fastdds::dds::TopicDataType* type, Counters* counters,
                                 MatchWaiter* match);
EndpointPtr CreateReaderEndpoint(const std::shared_ptr<ParticipantCore>& core,
                                 const TopicInfo& topic,
                                 eprosima::fastdds::dds::TopicDataType* type, Counters* counters,
                                 MatchWaiter* match, std::function<void(NativeReader*)> on_data);
bool WriteSample(Endpoint& writer, void* sample);
bool WaitForAcknowledgments(Endpoint& writer, std::chrono::nanoseconds timeout);
enum class TakeResult { kNone, kValid, kNoData };
/// Takes the next sample into *sample (a T); kNoData for dispose/unregister notices.
TakeResult TakeNextSample(NativeReader* reader, void* sample, int64_t* source_timestamp_ns);
const std::string& ParticipantName(const ParticipantCore& core);

}  // namespace detail

template <class T>
class Writer {
 public:
  ~Writer() = default;
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  /// Publishes a sample. For types with a header, fills header.publish_time_ns
  /// (wall clock), header.seq (1, 2, ... per writer) and, when empty,
  /// header.producer (the participant's name). False if Fast DDS refused it.
  bool Write(T& sample) {
    if constexpr (HasHeader<T>::value) {
      auto& h = sample.header();
      h.publish_time_ns(WallNowNs());
      h.seq(++seq_);
      if (h.producer().size() == 0) h.producer(detail::ParticipantName(*core_));
    }
    if (detail::WriteSample(*endpoint_, &sample)) {
      ++counters_.published;
      return true;
    }
    ++counters_.write_failures;
    return false;
  }

  EndpointStats Stats() const { return counters_.Snapshot(); }
  size_t Matched() const { return match_.Get(); }
  /// Waits until at least n readers are matched; false on timeout.
  bool WaitForMatch(size_t n, std::chrono::milliseconds timeout) {
    return match_.WaitFor(n, timeout);
  }
  const TopicInfo& topic() const { return topic_; }
  /// Waits until every matched reliable reader has acknowledged every sample
  /// written so far (a depth-1 writer's sample can then no longer be replaced
  /// before it was delivered); false on timeout.
  bool WaitForAcknowledgments(std::chrono::nanoseconds timeout) {
    return detail::WaitForAcknowledgments(*endpoint_, timeout);
  }

 private:
  friend class Participant;
  Writer(std::shared_ptr<detail::ParticipantCore> core, const TopicInfo& topic)
      : core_(std::move(core)), topic_(topic) {
    endpoint_ = detail::CreateWriterEndpoint(core_, topic_, new typename PubSubTypeOf<T>::type(),
                                             &counters_, &match_);
  }

  std::shared_ptr<detail::ParticipantCore> core_;
  TopicInfo topic_;
  detail::Counters counters_;
  detail::MatchWaiter match_;
  std::atomic<uint32_t> seq_{0};
  detail::EndpointPtr endpoint_;  // last: deleted first, before what its listener uses
};

template <class T>
class Reader {
 public:
  ~Reader() = default;
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;

  /// The oldest queued sample, if any.
  std::optional<T> Take() {
    std::optional<Received<T>> r = TakeReceived();
    if (!r) return std::nullopt;
    return std::move(r->sample);
  }
  /// Like Take(), with arrival and source times.
  std::optional<Received<T>> TakeReceived() {
    std::lock_guard<std::mutex> lock(mu_);
    if (queue_.empty()) return std::nullopt;
    Received<T> r = std::move(queue_.front());
    queue_.pop_front();
    return r;
  }
  size_t Queued() const {
    std::lock_guard<std::mutex> lock(mu_);
    return queue_.size();
  }

  EndpointStats Stats() const { return counters_.Snapshot(); }
  size_t Matched() const { return match_.Get(); }
  /// Waits until at least n writers are matched; false on timeout.
  bool WaitForMatch(size_t n, std::chrono::milliseconds timeout) {
    return match_.WaitFor(n, timeout);
  }
  const TopicInfo& topic() const { return topic_; }
  size_t queue_capacity() const { return capacity_; }

 private:
  friend class Participant;
  Reader(std::shared_ptr<detail::ParticipantCore> core, const TopicInfo& topic, Inbox* inbox,
         size_t capacity)
      : core_(std::move(core)),
        topic_(topic),
        inbox_(inbox),
        capacity_(capacity == 0 ? 1 : capacity) {
    endpoint_ = detail::CreateReaderEndpoint(
        core_, topic_, new CheckedPubSubType<T>(), &counters_, &match_,
        [this](detail::NativeReader* r) { OnDataAvailable(r); });
  }

  // Fast DDS listener thread: take everything, queue it, notify. Nothing else.
  void OnDataAvailable(detail::NativeReader* reader) {
    bool any = false;
    for (;;) {
      Received<T> r;
      const detail::TakeResult got =
          detail::TakeNextSample(reader, &r.sample, &r.source_timestamp_ns);
      if (got == detail::TakeResult::kNone) break;
      if (got == detail::TakeResult::kNoData) continue;
      r.receive_mono_ns = MonoNowNs();
      ++counters_.received;
      std::lock_guard<std::mutex> lock(mu_);
      if (queue_.size() >= capacity_) {
        queue_.pop_front();  // the freshest data matters most at 10 Hz
        ++counters_.dropped_queue_full;
      }
      queue_.push_back(std::move(r));
      any = true;
    }
    if (any && inbox_ != nullptr) inbox_->Notify();
  }

  std::shared_ptr<detail::ParticipantCore> core_;
  TopicInfo topic_;
  Inbox* inbox_;
  size_t capacity_;
  detail::Counters counters_;
  detail::MatchWaiter match_;
  mutable std::mutex mu_;
  std::deque<Received<T>> queue_;
  detail::EndpointPtr endpoint_;  // last: deleted first, before what its listener uses
};

/// A writer seen through discovery (any participant of the domain, this one included).
struct DiscoveredWriter {
  std::string topic;
  std::string type_name;
  std::string guid;              // the writer's GUID, as text
  std::string participant_guid;  // GUID prefix of its participant, as text
};

/// Discovery callbacks, called from Fast DDS threads (implementations lock).
class DiscoveryObserver {
 public:
  virtual ~DiscoveryObserver() = default;
  virtual void OnParticipant(const std::string& participant_guid, const std::string& name,
                             bool alive) {}
  virtual void OnWriter(const DiscoveredWriter& writer, bool alive) {}
};

/// Queued samples per reader unless the caller says otherwise.
constexpr size_t kDefaultReaderQueue = 8;

class Participant {
 public:
  /// Loads opts.profiles_file (see ResolveProfilesFile) and creates the
  /// participant from opts.participant_profile on opts.domain_id, named `name`.
  /// Throws DdsError with the file, profile and domain in the message.
  Participant(const DdsOptions& opts, const std::string& name);
  /// Same, reporting discovered participants and writers to `observer`
  /// (which must outlive the participant's entities).
  Participant(const DdsOptions& opts, const std::string& name, DiscoveryObserver* observer);
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  /// A writer on a registered topic; QoS from profile "<role>_writer".
  /// Throws DdsError if the topic is unregistered, T is not its type, or the
  /// profile is missing.
  template <class T>
  std::unique_ptr<Writer<T>> CreateWriter(const std::string& topic_name) {
    return std::unique_ptr<Writer<T>>(new Writer<T>(core_, CheckedTopic<T>(topic_name)));
  }
  /// A reader on a registered topic; QoS from profile "<role>_reader". At most
  /// queue_capacity samples wait for Take() (older ones are dropped and counted).
  /// `inbox` (may be null) is notified whenever samples arrive.
  template <class T>
  std::unique_ptr<Reader<T>> CreateReader(const std::string& topic_name, Inbox* inbox,
                                          size_t queue_capacity = kDefaultReaderQueue) {
    return std::unique_ptr<Reader<T>>(
        new Reader<T>(core_, CheckedTopic<T>(topic_name), inbox, queue_capacity));
  }

  const std::string& name() const;
  int domain_id() const;
  TopicNaming naming() const;                // how its topics and types are named on the wire
  const std::string& profiles_file() const;  // as resolved
  /// The Fast DDS participant, for the DDS layer's own tools (discovery).
  eprosima::fastdds::dds::DomainParticipant* native() const;

 private:
  template <class T>
  TopicInfo CheckedTopic(const std::string& topic_name) const {
    typename PubSubTypeOf<T>::type type;
    return CheckTopic(topic_name, type.getName());
  }
  TopicInfo CheckTopic(const std::string& topic_name, const std::string& type_name) const;

  std::shared_ptr<detail::ParticipantCore> core_;
};

}  // namespace mapunc::dds
