// Recordings of DDS topics in the ROS 2 bag SQLite layout (rosbag2 "sqlite3"
// storage): a `topics` table (id, name, type, serialization_format,
// offered_qos_profiles) and a `messages` table (id, topic_id, timestamp,
// data) whose data are CDR payloads with their encapsulation header, so
// existing bag tooling can open a recording. mapunc adds one table,
// `message_stamps` (message_id, source_stamp_ns), with the data's own stamp.
// Core library: knows bytes, not IDL types (dds/bag_io.hpp converts).
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace mapunc {

struct BagTopic {
  int64_t id = 0;
  std::string name;
  std::string type;  // IDL scoped name, e.g. "mapunc::msg::ProbVectorMap"
  std::string serialization_format = "cdr";
};

struct BagMessage {
  std::string topic;
  int64_t receive_time_ns = 0;  // when the recorder received it (rosbag2 `timestamp`)
  int64_t source_stamp_ns = 0;  // header.stamp_ns of the sample
  std::vector<uint8_t> data;    // CDR payload, encapsulation header included
};

class BagWriter {
 public:
  /// Creates (or truncates) the recording at `path`, and its directory if need be; throws
  /// std::runtime_error naming it.
  explicit BagWriter(const std::string& path);
  ~BagWriter();
  BagWriter(const BagWriter&) = delete;
  BagWriter& operator=(const BagWriter&) = delete;

  /// Registers a topic once (later calls with the same name are ignored).
  void AddTopic(const std::string& name, const std::string& type);
  /// Same, with the writer QoS as rosbag2 YAML (`offered_qos_profiles`).
  void AddTopic(const std::string& name, const std::string& type,
                const std::string& offered_qos_profiles);
  /// Appends one message; committed in batches, and on Flush()/destruction, so
  /// an interrupted recording keeps what was flushed.
  [[nodiscard]] bool Write(const BagMessage& message);
  void Flush();
  const std::string& path() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

class BagReader {
 public:
  /// Opens an existing recording read-only; throws std::runtime_error naming it.
  explicit BagReader(const std::string& path);
  ~BagReader();
  BagReader(const BagReader&) = delete;
  BagReader& operator=(const BagReader&) = delete;

  std::vector<BagTopic> Topics() const;
  /// Messages of `topic` (all topics when empty) in receive-time order.
  void ForEach(const std::string& topic, const std::function<void(const BagMessage&)>& fn) const;
  /// Same, restricted to receive times in [begin_ns, end_ns) (replay of a window).
  void ForEachInRange(const std::string& topic, int64_t begin_ns, int64_t end_ns,
                      const std::function<void(const BagMessage&)>& fn) const;
  /// Messages of `topic` (all when empty).
  int64_t Count(const std::string& topic) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mapunc
