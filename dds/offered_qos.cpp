#include "dds/offered_qos.hpp"

#include <cstdio>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <sstream>

namespace mapunc::dds {
namespace {

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::Duration_t;
using eprosima::fastrtps::types::ReturnCode_t;

bool Infinite(const Duration_t& d) { return d == eprosima::fastrtps::c_TimeInfinite; }

void YamlDuration(std::ostringstream& y, const char* key, const Duration_t& d) {
  // rmw's "infinite" is {2147483647, 4294967295}, the same as Fast DDS's.
  y << "  " << key << ":\n    sec: " << d.seconds << "\n    nsec: " << d.nanosec << "\n";
}

std::string Seconds(const Duration_t& d) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%g s", d.seconds + d.nanosec * 1e-9);
  return buf;
}

}  // namespace

OfferedQos DescribeOfferedQos(Participant& participant, const TopicInfo& topic) {
  const std::string profile = topic.qos_profile + "_writer";
  fdds::DataWriterQos qos;
  // The profiles are loaded process-wide; a publisher is the API that reads them.
  fdds::Publisher* pub = participant.native()->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  if (pub == nullptr) throw DdsError("cannot create a publisher to read profile '" + profile + "'");
  const ReturnCode_t rc = pub->get_datawriter_qos_from_profile(profile, qos);
  participant.native()->delete_publisher(pub);
  if (rc != ReturnCode_t::RETCODE_OK)
    throw DdsError("no data writer profile '" + profile + "' (topic '" + topic.name + "') in " +
                   participant.profiles_file());

  const bool reliable = qos.reliability().kind == fdds::RELIABLE_RELIABILITY_QOS;
  const bool transient_local = qos.durability().kind != fdds::VOLATILE_DURABILITY_QOS;
  const bool keep_all = qos.history().kind == fdds::KEEP_ALL_HISTORY_QOS;
  const bool automatic = qos.liveliness().kind == fdds::AUTOMATIC_LIVELINESS_QOS;
  std::ostringstream y;
  // rmw enums: history 1 keep_last, 2 keep_all; reliability 1 reliable,
  // 2 best_effort; durability 1 transient_local, 2 volatile; liveliness
  // 1 automatic, 3 manual_by_topic.
  y << "- history: " << (keep_all ? 2 : 1) << "\n";
  y << "  depth: " << (keep_all ? 0 : qos.history().depth) << "\n";
  y << "  reliability: " << (reliable ? 1 : 2) << "\n";
  y << "  durability: " << (transient_local ? 1 : 2) << "\n";
  YamlDuration(y, "deadline", qos.deadline().period);
  YamlDuration(y, "lifespan", qos.lifespan().duration);
  y << "  liveliness: " << (automatic ? 1 : 3) << "\n";
  YamlDuration(y, "liveliness_lease_duration", qos.liveliness().lease_duration);
  y << "  avoid_ros_namespace_conventions: false\n";

  std::string s =
      std::string(reliable ? "reliable" : "best_effort") +
      (transient_local ? " transient_local" : " volatile") +
      (keep_all ? " keep_all" : " keep_last(" + std::to_string(qos.history().depth) + ")");
  if (!Infinite(qos.deadline().period)) s += " deadline " + Seconds(qos.deadline().period);
  if (!Infinite(qos.lifespan().duration)) s += " lifespan " + Seconds(qos.lifespan().duration);
  return {topic.qos_profile, y.str(), s};
}

}  // namespace mapunc::dds
