// mapunc topics into an MCAP file that third-party tools decode without the
// project: one schema per IDL type (encoding "omgidl", the type's
// self-contained IDL text, dds/idl_schemas.hpp), one channel per topic
// (message encoding "cdr": the bytes exactly as on the DDS wire, with their
// 4-byte encapsulation header) whose metadata carries the writers' QoS:
//   qos_profile           the topic's QoS role (Fast DDS "<role>_writer"/"_reader")
//   qos                   the same in one line ("reliable transient_local keep_last(1) ...")
//   offered_qos_profiles  rosbag2's YAML of it
// Message log time = when the recorder received it, publish time = the DDS
// source timestamp (the writer's clock at write), both wall clock ns.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "dds/offered_qos.hpp"
#include "dds/topic_registry.hpp"
#include "recording/mcap_writer.hpp"

namespace mapunc::dds {

inline constexpr const char* kMcapQosRoleKey = "qos_profile";
inline constexpr const char* kMcapQosKey = "qos";
inline constexpr const char* kMcapOfferedQosKey = "offered_qos_profiles";

class McapRecording {
 public:
  /// Creates (or truncates) `path`; throws std::runtime_error naming it.
  explicit McapRecording(const std::string& path);

  /// Declares a registered topic (repeats ignored); throws std::out_of_range
  /// when its type is defined in no idl/ file.
  void AddTopic(const TopicInfo& topic, const OfferedQos& qos);
  /// Appends one message of a declared topic; false otherwise or on a write error.
  [[nodiscard]] bool Write(const std::string& topic, int64_t log_time_ns, int64_t publish_time_ns,
                           const std::vector<uint8_t>& cdr);
  /// Writes what is buffered (an interrupted recording keeps it).
  void Flush() { writer_.Flush(); }
  /// Completes the file (summary, footer); also done on destruction.
  bool Close() { return writer_.Close(); }
  const std::string& path() const { return writer_.path(); }

 private:
  McapWriter writer_;
  std::map<std::string, uint16_t> schemas_;   // type name -> schema id
  std::map<std::string, uint16_t> channels_;  // topic -> channel id
};

/// The MCAP file recorded beside a bag: "<path without .db3>.mcap".
std::string McapPathBeside(const std::string& bag_path);

}  // namespace mapunc::dds
