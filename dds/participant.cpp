#include "dds/participant.hpp"

#include <fastdds/rtps/attributes/PropertyPolicy.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>

#include <algorithm>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <map>
#include <mutex>
#include <set>
#include <sstream>

#include "common/log.hpp"
#include "dds/fastdds_log.hpp"
#include "dds/security_grants.hpp"
#include "dds/security_pki.hpp"
#include "dds/security_properties.hpp"
#include "dds/shm_cleanup.hpp"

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
  std::string security_identity;  // "" when DDS Security is off
  TopicNaming naming = TopicNaming::kNative;
  // False when the participant profile has no shared-memory transport: its
  // endpoints then stay off data-sharing too (see UsesSharedMemory).
  bool shared_memory = true;
  std::mutex mu;
  std::map<std::string, fdds::Topic*> topics;
  std::unique_ptr<fdds::DomainParticipantListener> listener;

  ~ParticipantCore() {
    if (participant == nullptr) return;
    participant->delete_contained_entities();
    fdds::DomainParticipantFactory::get_instance()->delete_participant(participant);
  }

  std::string Where() const {
    return "participant '" + name + "' (profile '" + participant_profile + "' in " + profiles_file +
           ", domain " + std::to_string(domain_id) +
           (naming == TopicNaming::kNative ? "" : ", ros2 naming") +
           (security_identity.empty() ? ""
                                      : ", DDS Security identity '" + security_identity + "'") +
           ")";
  }
  // Why an entity may have been refused: under DDS Security, its permissions.
  std::string PermissionHint(const char* what) const {
    if (security_identity.empty()) return " (inconsistent QoS?)";
    return std::string(" (inconsistent QoS, or the permissions of '") + security_identity +
           "' do not allow it to " + what + " this topic)";
  }

  // One Topic per name per participant, shared by its writers and readers.
  // Under ros2 naming the type is registered under its ROS 2 name (the
  // serialization is the same: the .msg files match the IDL field for field)
  // and the topic gets the "rt/" prefix.
  fdds::Topic* TopicFor(const TopicInfo& info, fdds::TypeSupport type) {
    std::lock_guard<std::mutex> lock(mu);
    if (type.get_type_name() != info.type_name)
      throw DdsError("topic '" + info.name + "' carries " + info.type_name + ", not " +
                     type.get_type_name());
    const std::string wire_type = WireTypeName(info.type_name, naming);
    type->setName(wire_type.c_str());
    if (participant->find_type(wire_type).empty() &&
        type.register_type(participant) != ReturnCode_t::RETCODE_OK)
      throw DdsError("cannot register type " + wire_type + " in " + Where());
    auto it = topics.find(info.name);
    if (it != topics.end()) return it->second;
    const std::string wire_topic = WireTopicName(info.name, naming);
    fdds::Topic* t = participant->create_topic(wire_topic, wire_type, fdds::TOPIC_QOS_DEFAULT);
    if (t == nullptr) throw DdsError("cannot create topic '" + wire_topic + "' in " + Where());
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

namespace {

class WriterListener : public fdds::DataWriterListener {
 public:
  WriterListener(Counters* c, MatchWaiter* m) : c_(c), m_(m) {}
  void on_publication_matched(fdds::DataWriter*, const fdds::PublicationMatchedStatus&) override;
  void on_offered_deadline_missed(fdds::DataWriter*,
                                  const fdds::OfferedDeadlineMissedStatus&) override;
  void on_offered_incompatible_qos(fdds::DataWriter*,
                                   const fdds::OfferedIncompatibleQosStatus&) override;
  void on_liveliness_lost(fdds::DataWriter*, const fdds::LivelinessLostStatus&) override;

 private:
  Counters* c_;
  MatchWaiter* m_;
};

class ReaderListener : public fdds::DataReaderListener {
 public:
  ReaderListener(Counters* c, MatchWaiter* m, std::function<void(fdds::DataReader*)> on_data)
      : c_(c), m_(m), on_data_(std::move(on_data)) {}
  void on_data_available(fdds::DataReader* reader) override { on_data_(reader); }
  void on_subscription_matched(fdds::DataReader*, const fdds::SubscriptionMatchedStatus&) override;
  void on_requested_deadline_missed(fdds::DataReader*,
                                    const fdds::RequestedDeadlineMissedStatus&) override;
  void on_liveliness_changed(fdds::DataReader*, const fdds::LivelinessChangedStatus&) override;
  void on_sample_rejected(fdds::DataReader*, const fdds::SampleRejectedStatus&) override;
  void on_requested_incompatible_qos(fdds::DataReader*,
                                     const fdds::RequestedIncompatibleQosStatus&) override;
  void on_sample_lost(fdds::DataReader*, const fdds::SampleLostStatus&) override;

 private:
  Counters* c_;
  MatchWaiter* m_;
  std::function<void(fdds::DataReader*)> on_data_;
};

uint64_t Change(int32_t total_count_change) {
  return static_cast<uint64_t>(total_count_change > 0 ? total_count_change : 1);
}

void WriterListener::on_publication_matched(fdds::DataWriter*,
                                            const fdds::PublicationMatchedStatus& s) {
  c_->matched = static_cast<uint64_t>(s.current_count);
  m_->Set(static_cast<size_t>(s.current_count));
}
void WriterListener::on_offered_deadline_missed(fdds::DataWriter*,
                                                const fdds::OfferedDeadlineMissedStatus& s) {
  c_->deadline_misses += Change(s.total_count_change);
}
void WriterListener::on_offered_incompatible_qos(fdds::DataWriter*,
                                                 const fdds::OfferedIncompatibleQosStatus& s) {
  c_->incompatible_qos += Change(s.total_count_change);
}
void WriterListener::on_liveliness_lost(fdds::DataWriter*, const fdds::LivelinessLostStatus& s) {
  c_->liveliness_changes += Change(s.total_count_change);
}

void ReaderListener::on_subscription_matched(fdds::DataReader*,
                                             const fdds::SubscriptionMatchedStatus& s) {
  c_->matched = static_cast<uint64_t>(s.current_count);
  m_->Set(static_cast<size_t>(s.current_count));
}
void ReaderListener::on_requested_deadline_missed(fdds::DataReader*,
                                                  const fdds::RequestedDeadlineMissedStatus& s) {
  c_->deadline_misses += Change(s.total_count_change);
}
void ReaderListener::on_liveliness_changed(fdds::DataReader*,
                                           const fdds::LivelinessChangedStatus& s) {
  ++c_->liveliness_changes;
  c_->alive_writers = static_cast<uint64_t>(s.alive_count);
}
void ReaderListener::on_sample_rejected(fdds::DataReader*, const fdds::SampleRejectedStatus& s) {
  c_->samples_rejected += Change(s.total_count_change);
}
void ReaderListener::on_requested_incompatible_qos(fdds::DataReader*,
                                                   const fdds::RequestedIncompatibleQosStatus& s) {
  c_->incompatible_qos += Change(s.total_count_change);
}
void ReaderListener::on_sample_lost(fdds::DataReader*, const fdds::SampleLostStatus& s) {
  c_->samples_lost += Change(s.total_count_change);
}

}  // namespace

struct Endpoint {
  std::shared_ptr<ParticipantCore> core;
  fdds::DataWriter* writer = nullptr;
  fdds::DataReader* reader = nullptr;
  std::unique_ptr<fdds::DataWriterListener> writer_listener;
  std::unique_ptr<fdds::DataReaderListener> reader_listener;
};

void EndpointDeleter::operator()(Endpoint* e) const {
  // The entity goes first: after delete_* returns no listener call is running.
  if (e->writer != nullptr) e->core->publisher->delete_datawriter(e->writer);
  if (e->reader != nullptr) e->core->subscriber->delete_datareader(e->reader);
  delete e;
}

EndpointPtr CreateWriterEndpoint(const std::shared_ptr<ParticipantCore>& core,
                                 const TopicInfo& topic, fdds::TopicDataType* type,
                                 Counters* counters, MatchWaiter* match) {
  fdds::Topic* t = core->TopicFor(topic, fdds::TypeSupport(type));
  const std::string profile = topic.qos_profile + "_writer";
  fdds::DataWriterQos qos;
  if (core->publisher->get_datawriter_qos_from_profile(profile, qos) != ReturnCode_t::RETCODE_OK)
    throw DdsError("no data writer profile '" + profile + "' (topic '" + topic.name + "') in " +
                   core->profiles_file);
  if (!core->shared_memory) qos.data_sharing().off();
  EndpointPtr e(new Endpoint);
  e->core = core;
  e->writer_listener = std::make_unique<WriterListener>(counters, match);
  e->writer =
      core->publisher->create_datawriter(t, qos, e->writer_listener.get(), fdds::StatusMask::all());
  if (e->writer == nullptr)
    throw DdsError("cannot create a writer on '" + topic.name + "' with profile '" + profile + "'" +
                   core->PermissionHint("publish") + " in " + core->Where());
  RestrictOwnShmFiles();  // its data-sharing pool was made 0644
  return e;
}

EndpointPtr CreateReaderEndpoint(const std::shared_ptr<ParticipantCore>& core,
                                 const TopicInfo& topic, fdds::TopicDataType* type,
                                 Counters* counters, MatchWaiter* match,
                                 std::function<void(NativeReader*)> on_data) {
  fdds::Topic* t = core->TopicFor(topic, fdds::TypeSupport(type));
  const std::string profile = topic.qos_profile + "_reader";
  fdds::DataReaderQos qos;
  if (core->subscriber->get_datareader_qos_from_profile(profile, qos) != ReturnCode_t::RETCODE_OK)
    throw DdsError("no data reader profile '" + profile + "' (topic '" + topic.name + "') in " +
                   core->profiles_file);
  if (!core->shared_memory) qos.data_sharing().off();
  EndpointPtr e(new Endpoint);
  e->core = core;
  e->reader_listener = std::make_unique<ReaderListener>(counters, match, std::move(on_data));
  e->reader = core->subscriber->create_datareader(t, qos, e->reader_listener.get(),
                                                  fdds::StatusMask::all());
  if (e->reader == nullptr)
    throw DdsError("cannot create a reader on '" + topic.name + "' with profile '" + profile + "'" +
                   core->PermissionHint("subscribe to") + " in " + core->Where());
  RestrictOwnShmFiles();
  return e;
}

bool WriteSample(Endpoint& writer, void* sample) { return writer.writer->write(sample); }

bool WaitForAcknowledgments(Endpoint& writer, std::chrono::nanoseconds timeout) {
  const int64_t ns = std::max<int64_t>(0, timeout.count());
  const eprosima::fastrtps::Duration_t d(static_cast<int32_t>(ns / 1000000000),
                                         static_cast<uint32_t>(ns % 1000000000));
  return writer.writer->wait_for_acknowledgments(d) == ReturnCode_t::RETCODE_OK;
}

TakeResult TakeNextSample(NativeReader* reader, void* sample, int64_t* source_timestamp_ns) {
  fdds::SampleInfo info;
  if (reader->take_next_sample(sample, &info) != ReturnCode_t::RETCODE_OK) return TakeResult::kNone;
  if (!info.valid_data) return TakeResult::kNoData;
  *source_timestamp_ns = info.source_timestamp.to_ns();
  return TakeResult::kValid;
}

const std::string& ParticipantName(const ParticipantCore& core) { return core.name; }

}  // namespace detail

namespace {

template <class T>
std::string Text(const T& v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

// Forwards discovery to a DiscoveryObserver. Installed with StatusMask::none():
// discovery callbacks do not depend on the mask, data statuses must stay with
// the readers' own listeners.
class DiscoveryForwarder : public fdds::DomainParticipantListener {
 public:
  explicit DiscoveryForwarder(DiscoveryObserver* o) : o_(o) {}
  void on_participant_discovery(
      fdds::DomainParticipant*,
      eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override {
    using S = eprosima::fastrtps::rtps::ParticipantDiscoveryInfo;
    const bool alive =
        info.status == S::DISCOVERED_PARTICIPANT || info.status == S::CHANGED_QOS_PARTICIPANT;
    o_->OnParticipant(Text(info.info.m_guid.guidPrefix), info.info.m_participantName.to_string(),
                      alive);
  }
  void on_publisher_discovery(fdds::DomainParticipant*,
                              eprosima::fastrtps::rtps::WriterDiscoveryInfo&& info) override {
    using S = eprosima::fastrtps::rtps::WriterDiscoveryInfo;
    DiscoveredWriter w;
    w.topic = info.info.topicName().to_string();
    w.type_name = info.info.typeName().to_string();
    w.guid = Text(info.info.guid());
    w.participant_guid = Text(info.info.guid().guidPrefix);
    o_->OnWriter(w, info.status != S::REMOVED_WRITER);
  }

 private:
  DiscoveryObserver* o_;
};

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

// Whether the participant profile puts it on shared memory. One without (the
// soak's observer: mapunc_localhost_udp) must hold no interprocess lock at
// all, so its endpoints are kept off data-sharing as well: a data-sharing
// writer signals each reader under a mutex in the reader's segment, and a
// writer SIGKILLed while holding it leaves it locked; Fast DDS 2.9 then
// aborts the reader's process ("owner died without unlocking?") when it next
// waits on it. Seen in a soak test: the observer died at the mapper's kill.
bool UsesSharedMemory(const fdds::DomainParticipantQos& qos) {
  if (qos.transport().use_builtin_transports) return true;
  const auto& transports = qos.transport().user_transports;
  return std::any_of(transports.begin(), transports.end(), [](const auto& t) {
    return dynamic_cast<const eprosima::fastdds::rtps::SharedMemTransportDescriptor*>(t.get()) !=
           nullptr;
  });
}

// DDS Security on exactly when a security directory is given, and then only
// with a profile that declares the plugins (its transports are sized for
// security: no data-sharing, so large samples go through the SHM transport).
// Fills the identity's file properties; returns the identity ("" = off).
std::string ApplySecurity(const DdsOptions& opts, const std::string& profiles_file,
                          fdds::DomainParticipantQos& qos) {
  using eprosima::fastrtps::rtps::PropertyPolicyHelper;
  const bool secure_profile =
      PropertyPolicyHelper::find_property(qos.properties(), kAuthPluginProperty) != nullptr;
  const std::string profile =
      "participant profile '" + opts.participant_profile + "' in " + profiles_file;
  if (opts.security_dir.empty()) {
    if (secure_profile)
      throw DdsError(profile +
                     " enables DDS Security but no security directory is given (--security DIR "
                     "or dds.security_dir; `mapunc security init --out DIR` makes one)");
    return "";
  }
  if (!secure_profile)
    throw DdsError("DDS Security (security directory '" + opts.security_dir +
                   "') needs a secure participant profile, but " + profile +
                   " does not enable it: use --dds-profiles configs/dds/localhost-secure.xml "
                   "(one host) or deploy/dds/secure.xml (vehicle)");
  const std::string identity =
      opts.security_identity.empty() ? kObserverIdentity : opts.security_identity;
  PropertyList props;
  try {
    props = SecurityProperties(opts.security_dir, identity);
  } catch (const SecurityError& e) {
    throw DdsError(std::string(e.what()) + " (identity '" + identity + "')");
  }
  for (const auto& [name, value] : props) {
    if (std::string* v = PropertyPolicyHelper::find_property(qos.properties(), name))
      *v = value;
    else
      qos.properties().properties().emplace_back(name, value);
  }
  return identity;
}

}  // namespace

Participant::Participant(const DdsOptions& opts, const std::string& name)
    : Participant(opts, name, nullptr) {}

Participant::Participant(const DdsOptions& opts, const std::string& name,
                         DiscoveryObserver* observer)
    : core_(std::make_shared<detail::ParticipantCore>()) {
  core_->name = name;
  core_->profiles_file = ResolveProfilesFile(opts.profiles_file);
  core_->participant_profile = opts.participant_profile;
  core_->domain_id = opts.domain_id;
  core_->naming = opts.naming;
  if (opts.domain_id < 0 || opts.domain_id > kMaxDomainId)
    throw DdsError("domain id " + std::to_string(opts.domain_id) + " is outside 0.." +
                   std::to_string(kMaxDomainId));
  RouteFastDdsLog();  // before the XML is read: its warnings go through the project's log
  LoadProfilesOnce(core_->profiles_file);
  // Once per process, before Fast DDS creates its segments: restrict their
  // mode and reclaim what dead processes left (dds/shm_cleanup.hpp).
  static std::once_flag shm_once;
  std::call_once(shm_once, [] {
    RestrictNewFilesToUserAndGroup();
    const ShmCleanup c = RemoveStaleShmFiles();
    if (c.files_removed > 0)
      LOG_INFO("dds", "removed " << c.files_removed << " stale Fast DDS file(s) from /dev/shm ("
                                 << c.bytes_removed / 1000000.0 << " MB) of dead processes");
  });

  auto* factory = fdds::DomainParticipantFactory::get_instance();
  fdds::DomainParticipantQos qos;
  if (factory->get_participant_qos_from_profile(opts.participant_profile, qos) !=
      ReturnCode_t::RETCODE_OK)
    throw DdsError("no participant profile '" + opts.participant_profile + "' in " +
                   core_->profiles_file);
  qos.name(name);
  core_->shared_memory = UsesSharedMemory(qos);
  core_->security_identity = ApplySecurity(opts, core_->profiles_file, qos);
  // StatusMask::none(): a participant listener with data statuses would take
  // samples before the readers' own listeners.
  if (observer != nullptr) core_->listener = std::make_unique<DiscoveryForwarder>(observer);
  core_->participant = factory->create_participant(opts.domain_id, qos, core_->listener.get(),
                                                   fdds::StatusMask::none());
  if (core_->participant == nullptr) {
    if (core_->security_identity.empty()) throw DdsError("cannot create " + core_->Where());
    throw DdsError("cannot create " + core_->Where() + ": DDS Security refused it: " +
                   DiagnoseIdentity(opts.security_dir, core_->security_identity));
  }
  core_->publisher = core_->participant->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  core_->subscriber = core_->participant->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  if (core_->publisher == nullptr || core_->subscriber == nullptr)
    throw DdsError("cannot create publisher/subscriber of " + core_->Where());
  RestrictOwnShmFiles();  // the SHM transport's segment and ports
}

Participant::~Participant() = default;

const std::string& Participant::name() const { return core_->name; }
int Participant::domain_id() const { return core_->domain_id; }
TopicNaming Participant::naming() const { return core_->naming; }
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
