#include "viewer/foxglove_server.hpp"

#include <atomic>
#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/websocket.hpp>
#include <cstdio>
#include <deque>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <set>
#include <stdexcept>
#include <thread>
#include <vector>

namespace mapunc::viewer {
namespace {

namespace beast = boost::beast;
namespace websocket = beast::websocket;
namespace net = boost::asio;
using tcp = net::ip::tcp;
using nlohmann::json;

// Frames a client may have queued before the oldest message data is dropped.
constexpr size_t kMaxQueuedFrames = 256;

json AdvertiseJson(const std::map<uint32_t, FoxgloveChannel>& channels) {
  json list = json::array();
  for (const auto& [id, c] : channels)
    list.push_back({{"id", id},
                    {"topic", c.topic},
                    {"encoding", c.encoding},
                    {"schemaName", c.schema_name},
                    {"schema", c.schema},
                    {"schemaEncoding", c.schema_encoding}});
  return {{"op", "advertise"}, {"channels", list}};
}

}  // namespace

class Session;

struct FoxgloveServer::Impl : std::enable_shared_from_this<FoxgloveServer::Impl> {
  std::string name, address;
  uint16_t port = 0;
  net::io_context ioc;
  tcp::acceptor acceptor{ioc};
  std::thread thread;
  mutable std::mutex mu;  // channels (written by AddChannel)
  std::map<uint32_t, FoxgloveChannel> channels;
  uint32_t next_channel = 1;
  std::set<std::shared_ptr<Session>> sessions;  // io thread only
  std::atomic<uint64_t> connections{0}, sent{0}, dropped{0}, clients{0};

  void Accept();
};

// One client connection; lives on the io thread.
class Session : public std::enable_shared_from_this<Session> {
 public:
  Session(tcp::socket socket, std::shared_ptr<FoxgloveServer::Impl> server)
      : ws_(std::move(socket)), server_(std::move(server)) {}

  void Start() {
    ws_.set_option(websocket::stream_base::timeout::suggested(beast::role_type::server));
    ws_.set_option(websocket::stream_base::decorator([](websocket::response_type& res) {
      res.set(beast::http::field::sec_websocket_protocol, kFoxgloveSubprotocol);
      res.set(beast::http::field::server, "mapunc");
    }));
    ws_.async_accept([self = shared_from_this()](beast::error_code ec) { self->OnAccept(ec); });
  }

  // Sends a text frame (never dropped).
  void SendText(std::string text) { Enqueue(std::make_shared<std::string>(std::move(text)), true); }

  // Message data for `channel` when this client subscribed to it.
  void SendData(uint32_t channel, uint64_t time_ns,
                const std::shared_ptr<const std::string>& payload) {
    auto sub = by_channel_.find(channel);
    if (sub == by_channel_.end()) return;
    auto frame = std::make_shared<std::string>();
    frame->reserve(13 + payload->size());
    frame->push_back(0x01);  // message data
    for (int i = 0; i < 4; ++i) frame->push_back(static_cast<char>(sub->second >> (8 * i)));
    for (int i = 0; i < 8; ++i) frame->push_back(static_cast<char>(time_ns >> (8 * i)));
    frame->append(*payload);
    size_t queued_data = 0;
    for (const auto& f : queue_) queued_data += !f.text;
    if (queued_data >= kMaxQueuedFrames) {
      // Drop the oldest queued message data (not the one being written).
      for (auto it = queue_.begin() + 1; it != queue_.end(); ++it)
        if (!it->text) {
          queue_.erase(it);
          ++server_->dropped;
          break;
        }
    }
    ++server_->sent;
    Enqueue(std::move(frame), false);
  }

  void Advertise(const std::map<uint32_t, FoxgloveChannel>& channels) {
    SendText(AdvertiseJson(channels).dump());
  }

  void Close() {
    beast::error_code ec;
    ws_.next_layer().close(ec);
  }

 private:
  struct Frame {
    std::shared_ptr<const std::string> data;
    bool text;
  };

  void OnAccept(beast::error_code ec) {
    if (ec) return Gone();
    accepted_ = true;
    SendText(json{{"op", "serverInfo"},
                  {"name", server_->name},
                  {"capabilities", json::array()},
                  {"supportedEncodings", json::array()},
                  {"metadata", json::object()},
                  {"sessionId", std::to_string(server_->connections.load())}}
                 .dump());
    {
      std::lock_guard<std::mutex> lock(server_->mu);
      Advertise(server_->channels);
    }
    Read();
  }

  void Read() {
    ws_.async_read(buffer_, [self = shared_from_this()](beast::error_code ec, size_t) {
      if (ec) return self->Gone();
      self->OnMessage(beast::buffers_to_string(self->buffer_.data()), self->ws_.got_text());
      self->buffer_.consume(self->buffer_.size());
      self->Read();
    });
  }

  void Status(int level, const std::string& message) {
    SendText(json{{"op", "status"}, {"level", level}, {"message", message}}.dump());
  }

  // Client operations: subscribe / unsubscribe (the others are not offered).
  void OnMessage(const std::string& text, bool is_text) {
    if (!is_text) return Status(2, "binary client messages are not supported");
    const json m = json::parse(text, nullptr, false);
    if (m.is_discarded() || !m.is_object() || !m.contains("op"))
      return Status(2, "not a JSON operation: " + text.substr(0, 80));
    const std::string op = m["op"].is_string() ? m["op"].get<std::string>() : "";
    if (op == "subscribe" && m.contains("subscriptions") && m["subscriptions"].is_array()) {
      std::lock_guard<std::mutex> lock(server_->mu);
      for (const auto& s : m["subscriptions"]) {
        if (!s.contains("id") || !s.contains("channelId") || !s["id"].is_number_unsigned() ||
            !s["channelId"].is_number_unsigned()) {
          Status(2, "subscribe: each subscription needs id and channelId");
          continue;
        }
        const uint32_t id = s["id"], channel = s["channelId"];
        if (!server_->channels.count(channel)) {
          Status(1, "subscribe: no channel " + std::to_string(channel));
          continue;
        }
        by_channel_[channel] = id;
      }
    } else if (op == "unsubscribe" && m.contains("subscriptionIds") &&
               m["subscriptionIds"].is_array()) {
      for (const auto& id : m["subscriptionIds"])
        for (auto it = by_channel_.begin(); it != by_channel_.end();)
          it = (id.is_number_unsigned() && it->second == id.get<uint32_t>()) ? by_channel_.erase(it)
                                                                             : std::next(it);
    } else {
      Status(1, "operation '" + op + "' is not supported by this server");
    }
  }

  void Enqueue(std::shared_ptr<const std::string> data, bool text) {
    if (!accepted_ || gone_) return;
    queue_.push_back({std::move(data), text});
    if (queue_.size() == 1) Write();
  }

  void Write() {
    ws_.text(queue_.front().text);
    ws_.async_write(net::buffer(*queue_.front().data),
                    [self = shared_from_this()](beast::error_code ec, size_t) {
                      if (ec) return self->Gone();
                      self->queue_.pop_front();
                      if (!self->queue_.empty()) self->Write();
                    });
  }

  void Gone() {
    if (gone_) return;
    gone_ = true;
    queue_.clear();
    if (server_->sessions.erase(shared_from_this())) --server_->clients;
  }

  websocket::stream<tcp::socket> ws_;
  std::shared_ptr<FoxgloveServer::Impl> server_;
  beast::flat_buffer buffer_;
  std::deque<Frame> queue_;
  std::map<uint32_t, uint32_t> by_channel_;  // channel id -> subscription id
  bool accepted_ = false, gone_ = false;
};

void FoxgloveServer::Impl::Accept() {
  acceptor.async_accept([self = shared_from_this()](beast::error_code ec, tcp::socket socket) {
    if (ec) return;  // acceptor closed
    auto s = std::make_shared<Session>(std::move(socket), self);
    self->sessions.insert(s);
    ++self->connections;
    ++self->clients;
    s->Start();
    self->Accept();
  });
}

FoxgloveServer::FoxgloveServer(const std::string& address, uint16_t port, const std::string& name)
    : impl_(std::make_shared<Impl>()) {
  impl_->name = name;
  impl_->address = address;
  try {
    const tcp::endpoint ep(net::ip::make_address(address), port);
    impl_->acceptor.open(ep.protocol());
    impl_->acceptor.set_option(net::socket_base::reuse_address(true));
    impl_->acceptor.bind(ep);
    impl_->acceptor.listen();
    impl_->port = impl_->acceptor.local_endpoint().port();
  } catch (const std::exception& e) {
    throw std::runtime_error("viewer: cannot listen on " + address + ":" + std::to_string(port) +
                             ": " + e.what());
  }
  impl_->Accept();
  impl_->thread = std::thread([impl = impl_] { impl->ioc.run(); });
}

FoxgloveServer::~FoxgloveServer() {
  net::post(impl_->ioc, [impl = impl_] {
    beast::error_code ec;
    impl->acceptor.close(ec);
    for (const auto& s :
         std::vector<std::shared_ptr<Session>>(impl->sessions.begin(), impl->sessions.end()))
      s->Close();
    impl->sessions.clear();
    impl->ioc.stop();
  });
  impl_->thread.join();
}

uint32_t FoxgloveServer::AddChannel(const FoxgloveChannel& channel) {
  uint32_t id;
  std::map<uint32_t, FoxgloveChannel> one;
  {
    std::lock_guard<std::mutex> lock(impl_->mu);
    id = impl_->next_channel++;
    impl_->channels[id] = channel;
    one[id] = channel;
  }
  net::post(impl_->ioc, [impl = impl_, one] {
    for (const auto& s : impl->sessions) s->Advertise(one);
  });
  return id;
}

void FoxgloveServer::Publish(uint32_t channel, uint64_t receive_time_ns, const void* data,
                             size_t size) {
  auto payload = std::make_shared<const std::string>(static_cast<const char*>(data), size);
  net::post(impl_->ioc, [impl = impl_, channel, receive_time_ns, payload] {
    for (const auto& s : impl->sessions) s->SendData(channel, receive_time_ns, payload);
  });
}

uint16_t FoxgloveServer::port() const { return impl_->port; }
const std::string& FoxgloveServer::address() const { return impl_->address; }

ServerStats FoxgloveServer::Stats() const {
  ServerStats s;
  s.clients = impl_->clients;
  s.connections = impl_->connections;
  s.messages_sent = impl_->sent;
  s.messages_dropped = impl_->dropped;
  return s;
}

}  // namespace mapunc::viewer
