#include "dds/mcap_recording.hpp"

#include "dds/idl_schemas.hpp"

namespace mapunc::dds {

McapRecording::McapRecording(const std::string& path) : writer_(path, "mapunc") {}

void McapRecording::AddTopic(const TopicInfo& topic, const OfferedQos& qos) {
  if (channels_.count(topic.name)) return;
  auto schema = schemas_.find(topic.type_name);
  if (schema == schemas_.end()) {
    const uint16_t id =
        writer_.AddSchema(topic.type_name, kIdlSchemaEncoding, IdlSchemaText(topic.type_name));
    schema = schemas_.emplace(topic.type_name, id).first;
  }
  channels_[topic.name] = writer_.AddChannel(
      topic.name, schema->second, kCdrMessageEncoding,
      {{kMcapQosRoleKey, qos.role}, {kMcapQosKey, qos.summary}, {kMcapOfferedQosKey, qos.yaml}});
}

bool McapRecording::Write(const std::string& topic, int64_t log_time_ns, int64_t publish_time_ns,
                          const std::vector<uint8_t>& cdr) {
  auto it = channels_.find(topic);
  if (it == channels_.end()) return false;
  return writer_.Write(it->second, static_cast<uint64_t>(log_time_ns),
                       static_cast<uint64_t>(publish_time_ns), cdr.data(), cdr.size());
}

std::string McapPathBeside(const std::string& bag_path) {
  const std::string ext = ".db3";
  if (bag_path.size() > ext.size() &&
      bag_path.compare(bag_path.size() - ext.size(), ext.size(), ext) == 0)
    return bag_path.substr(0, bag_path.size() - ext.size()) + ".mcap";
  return bag_path + ".mcap";
}

}  // namespace mapunc::dds
