// A Foxglove WebSocket server (protocol "foxglove.websocket.v1",
// https://github.com/foxglove/ws-protocol): Foxglove Studio connects, gets
// serverInfo and the advertised channels (topic, encoding, schema), subscribes
// to some, and receives each published message as a binary "message data"
// frame (opcode 1, subscription id, receive time, payload). Runs its own
// network thread (Boost.Beast on one io_context); Publish() may be called
// from any thread. A client that reads too slowly loses its oldest queued
// messages (counted), never blocks the publisher.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

namespace mapunc::viewer {

inline constexpr const char* kFoxgloveSubprotocol = "foxglove.websocket.v1";

struct FoxgloveChannel {
  std::string topic;
  std::string encoding;         // "cdr", "json"
  std::string schema_name;      // "mapunc::msg::ProbVectorMap", "foxglove.SceneUpdate"
  std::string schema;           // the schema text (IDL, JSON Schema)
  std::string schema_encoding;  // "omgidl", "jsonschema"
};

struct ServerStats {
  uint64_t clients = 0;           // connected now
  uint64_t connections = 0;       // accepted since start
  uint64_t messages_sent = 0;     // message data frames queued to clients
  uint64_t messages_dropped = 0;  // dropped from a slow client's full queue
};

class FoxgloveServer {
 public:
  /// Listens on `address`:`port` (port 0: any free one); throws
  /// std::runtime_error naming the address when it cannot bind.
  FoxgloveServer(const std::string& address, uint16_t port, const std::string& name);
  ~FoxgloveServer();  // closes every connection, stops the thread
  FoxgloveServer(const FoxgloveServer&) = delete;
  FoxgloveServer& operator=(const FoxgloveServer&) = delete;

  /// Advertises a channel (to clients connected now and later); its id.
  uint32_t AddChannel(const FoxgloveChannel& channel);
  /// Sends one message to every client subscribed to `channel`.
  void Publish(uint32_t channel, uint64_t receive_time_ns, const void* data, size_t size);
  uint16_t port() const;
  const std::string& address() const;
  ServerStats Stats() const;

  struct Impl;

 private:
  std::shared_ptr<Impl> impl_;
};

}  // namespace mapunc::viewer
