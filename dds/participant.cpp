#include "dds/participant.hpp"

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/dds/topic/Topic.hpp>

#include <map>
#include <set>

namespace mapunc::dds {

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;

namespace detail {

struct ParticipantCore {
  fdds::DomainParticipant* participant = nullptr;
  fdds::Publisher* publisher = nullptr;
  fdds::Subscriber* subscriber = nullptr;
  std::string name;
  std::string profiles_file;
  std::string participant_profile;
  int domain_id = 0;
  std::mutex mu;
  std::map<std::string, fdds::Topic*> topics;

  ~ParticipantCore() {
    if (participant == nullptr) return;
    participant->delete_contained_entities();
    fdds::DomainParticipantFactory::get_instance()->delete_participant(participant);
  }

  std::string Where() const {
    return "participant '" + name + "' (profile '" + participant_profile + "' in " +
           profiles_file + ", domain " + std::to_string(domain_id) + ")";
  }

  // One Topic per name per participant, shared by its writers and readers.
  fdds::Topic* TopicFor(const TopicInfo& info, fdds::TypeSupport type) {
    std::lock_guard<std::mutex> lock(mu);
    if (type.get_type_name() != info.type_name)
      throw DdsError("topic '" + info.name + "' carries " + info.type_name + ", not " +
                     type.get_type_name());
    if (participant->find_type(info.type_name).empty() &&
        type.register_type(participant) != ReturnCode_t::RETCODE_OK)
      throw DdsError("cannot register type " + info.type_name + " in " + Where());
    auto it = topics.find(info.name);
    if (it != topics.end()) return it->second;
    fdds::Topic* t = participant->create_topic(info.name, info.type_name, fdds::TOPIC_QOS_DEFAULT);
    if (t == nullptr) throw DdsError("cannot create topic '" + info.name + "' in " + Where());
    topics[info.name] = t;
    return t;
  }
};

EndpointStats Counters::Snapshot() const {
  EndpointStats s;
  s.published = published;
  s.write_failures = write_failures;
  s.received = received;
  s.matched = matched;
  s.deadline_misses = deadline_misses;
  s.liveliness_changes = liveliness_changes;
  s.alive_writers = alive_writers;
  s.samples_lost = samples_lost;
  s.samples_rejected = samples_rejected;
  s.incompatible_qos = incompatible_qos;
  s.dropped_queue_full = dropped_queue_full;
  return s;
}

void MatchWaiter::Set(size_t n) {
  {
    std::lock_guard<std::mutex> lock(mu_);
    matched_ = n;
  }
  cv_.notify_all();
}

size_t MatchWaiter::Get() const {
  std::lock_guard<std::mutex> lock(mu_);
  return matched_;
}

bool MatchWaiter::WaitFor(size_t n, std::chrono::milliseconds timeout) {
  std::unique_lock<std::mutex> lock(mu_);
  return cv_.wait_for(lock, timeout, [&] { return matched_ >= n; });
}

void WriterListener::on_publication_matched(fdds::DataWriter*,
                                            const fdds::PublicationMatchedStatus& s) {
  c_->matched = static_cast<uint64_t>(s.current_count);
  m_->Set(static_cast<size_t>(s.current_count));
}
void WriterListener::on_offered_deadline_missed(fdds::DataWriter*,
                                                const fdds::OfferedDeadlineMissedStatus& s) {
  c_->deadline_misses += static_cast<uint64_t>(s.total_count_change > 0 ? s.total_count_change : 1);
}
void WriterListener::on_offered_incompatible_qos(fdds::DataWriter*,
                                                 const fdds::OfferedIncompatibleQosStatus& s) {
  c_->incompatible_qos += static_cast<uint64_t>(s.total_count_change > 0 ? s.total_count_change : 1);
}
void WriterListener::on_liveliness_lost(fdds::DataWriter*, const fdds::LivelinessLostStatus& s) {
  c_->liveliness_changes +=
      static_cast<uint64_t>(s.total_count_change > 0 ? s.total_count_change : 1);
}

void ReaderListener::on_subscription_matched(fdds::DataReader*,
                                             const fdds::SubscriptionMatchedStatus& s) {
  c_->matched = static_cast<uint64_t>(s.current_count);
  m_->Set(static_cast<size_t>(s.current_count));
}
void ReaderListener::on_requested_deadline_missed(fdds::DataReader*,
                                                  const fdds::RequestedDeadlineMissedStatus& s) {
  c_->deadline_misses += static_cast<uint64_t>(s.total_count_change > 0 ? s.total_count_change : 1);
}
void ReaderListener::on_liveliness_changed(fdds::DataReader*,
                                           const fdds::LivelinessChangedStatus& s) {
  ++c_->liveliness_changes;
  c_->alive_writers = static_cast<uint64_t>(s.alive_count);
}
void ReaderListener::on_sample_rejected(fdds::DataReader*, const fdds::SampleRejectedStatus& s) {
  c_->samples_rejected +=
      static_cast<uint64_t>(s.total_count_change > 0 ? s.total_count_change : 1);
}
void ReaderListener::on_requested_incompatible_qos(
    fdds::DataReader*, const fdds::RequestedIncompatibleQosStatus& s) {
  c_->incompatible_qos += static_cast<uint64_t>(s.total_count_change > 0 ? s.total_count_change : 1);
}
void ReaderListener::on_sample_lost(fdds::DataReader*, const fdds::SampleLostStatus& s) {
  c_->samples_lost += static_cast<uint64_t>(s.total_count_change > 0 ? s.total_count_change : 1);
}

fdds::DataWriter* CreateDataWriter(ParticipantCore& core, const TopicInfo& topic,
                                   fdds::TypeSupport type, WriterListener* listener) {
  fdds::Topic* t = core.TopicFor(topic, type);
  const std::string profile = topic.qos_profile + "_writer";
  fdds::DataWriterQos qos;
  if (core.publisher->get_datawriter_qos_from_profile(profile, qos) != ReturnCode_t::RETCODE_OK)
    throw DdsError("no data writer profile '" + profile + "' (topic '" + topic.name + "') in " +
                   core.profiles_file);
  fdds::DataWriter* w = core.publisher->create_datawriter(t, qos, listener, fdds::StatusMask::all());
  if (w == nullptr)
    throw DdsError("cannot create a writer on '" + topic.name + "' with profile '" + profile +
                   "' (inconsistent QoS?) in " + core.Where());
  return w;
}

fdds::DataReader* CreateDataReader(ParticipantCore& core, const TopicInfo& topic,
                                   fdds::TypeSupport type, ReaderListener* listener) {
  fdds::Topic* t = core.TopicFor(topic, type);
  const std::string profile = topic.qos_profile + "_reader";
  fdds::DataReaderQos qos;
  if (core.subscriber->get_datareader_qos_from_profile(profile, qos) != ReturnCode_t::RETCODE_OK)
    throw DdsError("no data reader profile '" + profile + "' (topic '" + topic.name + "') in " +
                   core.profiles_file);
  fdds::DataReader* r =
      core.subscriber->create_datareader(t, qos, listener, fdds::StatusMask::all());
  if (r == nullptr)
    throw DdsError("cannot create a reader on '" + topic.name + "' with profile '" + profile +
                   "' (inconsistent QoS?) in " + core.Where());
  return r;
}

void DeleteDataWriter(ParticipantCore& core, fdds::DataWriter* writer) {
  if (writer != nullptr) core.publisher->delete_datawriter(writer);
}

void DeleteDataReader(ParticipantCore& core, fdds::DataReader* reader) {
  if (reader != nullptr) core.subscriber->delete_datareader(reader);
}

const std::string& ParticipantName(const ParticipantCore& core) { return core.name; }

}  // namespace detail

namespace {

// Loading a file twice makes Fast DDS warn about duplicate profiles; load once.
void LoadProfilesOnce(const std::string& file) {
  static std::mutex mu;
  static std::set<std::string> loaded;
  std::lock_guard<std::mutex> lock(mu);
  if (loaded.count(file)) return;
  if (fdds::DomainParticipantFactory::get_instance()->load_XML_profiles_file(file) !=
      ReturnCode_t::RETCODE_OK)
    throw DdsError("cannot load the DDS profiles file '" + file +
                   "' (missing or invalid XML; see the Fast DDS error above)");
  loaded.insert(file);
}

}  // namespace

Participant::Participant(const DdsOptions& opts, const std::string& name)
    : core_(std::make_shared<detail::ParticipantCore>()) {
  core_->name = name;
  core_->profiles_file = ResolveProfilesFile(opts.profiles_file);
  core_->participant_profile = opts.participant_profile;
  core_->domain_id = opts.domain_id;
  if (opts.domain_id < 0 || opts.domain_id > kMaxDomainId)
    throw DdsError("domain id " + std::to_string(opts.domain_id) + " is outside 0.." +
                   std::to_string(kMaxDomainId));
  LoadProfilesOnce(core_->profiles_file);

  auto* factory = fdds::DomainParticipantFactory::get_instance();
  fdds::DomainParticipantQos qos;
  if (factory->get_participant_qos_from_profile(opts.participant_profile, qos) !=
      ReturnCode_t::RETCODE_OK)
    throw DdsError("no participant profile '" + opts.participant_profile + "' in " +
                   core_->profiles_file);
  qos.name(name);
  // StatusMask::none(): a participant listener with data statuses would take
  // samples before the readers' own listeners.
  core_->participant =
      factory->create_participant(opts.domain_id, qos, nullptr, fdds::StatusMask::none());
  if (core_->participant == nullptr) throw DdsError("cannot create " + core_->Where());
  core_->publisher = core_->participant->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  core_->subscriber = core_->participant->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  if (core_->publisher == nullptr || core_->subscriber == nullptr)
    throw DdsError("cannot create publisher/subscriber of " + core_->Where());
}

Participant::~Participant() = default;

const std::string& Participant::name() const { return core_->name; }
int Participant::domain_id() const { return core_->domain_id; }
const std::string& Participant::profiles_file() const { return core_->profiles_file; }
fdds::DomainParticipant* Participant::native() const { return core_->participant; }

TopicInfo Participant::CheckTopic(const std::string& topic_name,
                                  const std::string& type_name) const {
  const TopicInfo* info = nullptr;
  for (const auto& t : AllTopics())
    if (t.name == topic_name) info = &t;
  if (info == nullptr) throw DdsError("topic '" + topic_name + "' is not in the topic registry");
  if (info->type_name != type_name)
    throw DdsError("topic '" + topic_name + "' carries " + info->type_name + ", not " + type_name);
  return *info;
}

}  // namespace mapunc::dds
