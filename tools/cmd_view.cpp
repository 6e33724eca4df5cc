// `mapunc view`: the live topics in Foxglove Studio. Subscribes to registered
// topics and serves them over the Foxglove WebSocket protocol
// (viewer/foxglove_server.hpp): one channel per topic with its omgidl schema
// and the CDR bytes as on the wire — the same as in recording.mcap — plus
// `mapunc/scene`, foxglove.SceneUpdate JSON (viewer/scene_update.hpp) that
// Foxglove's 3D panel draws: map lines, 1-sigma ellipses, prediction modes.
// Binds 127.0.0.1 unless told otherwise.
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "common/args.hpp"
#include "common/time.hpp"
#include "dds/adapters.hpp"
#include "dds/cdr_codec.hpp"
#include "dds/dds_options.hpp"
#include "dds/idl_schemas.hpp"
#include "dds/participant.hpp"
#include "dds/shutdown.hpp"
#include "dds/topic_registry.hpp"
#include "dds/type_dispatch.hpp"
#include "tools/command_registry.hpp"
#include "tools/topic_list.hpp"
#include "viewer/foxglove_server.hpp"
#include "viewer/scene_update.hpp"

namespace mapunc::tools {
namespace {

constexpr const char* kHelp =
    "usage: mapunc view [--address A] [--port P] [--topics LIST] [--domain-id N]\n"
    "\n"
    "Serves the live DDS topics to Foxglove Studio over the Foxglove WebSocket protocol\n"
    "(foxglove.websocket.v1): in Foxglove, Open connection -> Foxglove WebSocket ->\n"
    "ws://A:P. Each topic is a channel with its IDL schema (omgidl) and CDR messages;\n"
    "mapunc/scene (foxglove.SceneUpdate, JSON) draws the map's lines, 1-sigma ellipses\n"
    "and the predicted modes in the 3D panel (frame \"global\").\n"
    "\n"
    "options:\n"
    "  --address A            interface to listen on (default 127.0.0.1: this machine only)\n"
    "  --port P               TCP port (default 8765; 0: any free port, printed)\n"
    "  --topics LIST          comma-separated topics, or `all` (default: every registered\n"
    "                         topic but the camera images)\n"
    "  --duration-s S         stop after S seconds (default: until Ctrl-C / SIGTERM)\n";

int64_t MonoToWall() { return WallNowNs() - MonoNowNs(); }

// One topic: a typed reader feeding its channel (and the scene for maps and predictions).
struct ViewChannel {
  virtual ~ViewChannel() = default;
  virtual size_t Forward(viewer::FoxgloveServer& server) = 0;
  uint32_t channel = 0;
  uint32_t scene = 0;
  uint64_t rejected = 0;  // did not convert for the scene (adapters' checks)
};

template <class T>
struct TypedViewChannel : ViewChannel {
  std::unique_ptr<dds::Reader<T>> reader;
  int64_t mono_to_wall = MonoToWall();

  size_t Forward(viewer::FoxgloveServer& server) override {
    size_t n = 0;
    // Only what is queued now: a topic that arrives faster than it is
    // forwarded must not starve the others.
    for (size_t queued = reader->Queued(); queued > 0; --queued) {
      auto r = reader->TakeReceived();
      if (!r) break;
      const uint64_t t = static_cast<uint64_t>(r->receive_mono_ns + mono_to_wall);
      const std::vector<uint8_t> cdr = dds::SerializeCdr(r->sample);
      server.Publish(channel, t, cdr.data(), cdr.size());
      ++n;
      if constexpr (std::is_same_v<T, msg::ProbVectorMap>)
        Scene<VectorMap>(server, t, r->sample, &viewer::MapSceneUpdate);
      if constexpr (std::is_same_v<T, msg::PredictedTrajectories>)
        Scene<PredictionSet>(server, t, r->sample, &viewer::PredictionsSceneUpdate);
    }
    return n;
  }
  // The sample converted to its core type (the adapters' checks) and drawn.
  template <class Core, class Draw>
  void Scene(viewer::FoxgloveServer& server, uint64_t t, const T& sample, Draw draw) {
    Core core;
    if (!dds::FromMsg(sample, &core).ok()) {
      ++rejected;
      return;
    }
    const std::string text = draw(core).dump();
    server.Publish(scene, t, text.data(), text.size());
  }
};

std::vector<std::string> DefaultTopics() {
  std::vector<std::string> out;
  for (const auto& t : dds::AllTopics())
    if (t.type_name != "mapunc::msg::CameraImage") out.push_back(t.name);
  return out;
}

int RunView(int argc, char** argv) {
  std::vector<std::string> value_flags = {"address", "port", "topics", "duration-s"};
  value_flags.insert(value_flags.end(), dds::kDdsValueFlags.begin(), dds::kDdsValueFlags.end());
  Args args(argc, argv, value_flags, {});
  if (args.Help()) {
    std::printf("%s%s", kHelp, dds::kDdsFlagsHelp);
    return 0;
  }
  const std::string address = args.Get("address", "127.0.0.1");
  const int port = args.Int("port", 8765);
  if (port < 0 || port > 65535) throw ArgError("--port must be in 0..65535");
  const double duration_s = args.Double("duration-s", 0.0);
  if (duration_s < 0) throw ArgError("--duration-s must be >= 0");
  const std::vector<std::string> topics =
      args.Has("topics") ? SplitTopicList(args.Get("topics")) : DefaultTopics();
  if (topics.empty()) throw ArgError("--topics: no topic given");
  for (const auto& t : topics) dds::FindTopic(t);  // unknown topic: stop now, naming it

  dds::DdsOptions opts = dds::LocalDdsOptions();
  dds::ApplyDdsArgs(opts, args);
  dds::InstallShutdownHandlers();
  dds::Participant participant(opts, "mapunc_view");
  viewer::FoxgloveServer server(address, static_cast<uint16_t>(port), "mapunc");
  const uint32_t scene = server.AddChannel({viewer::kSceneTopic, "json", viewer::kSceneSchemaName,
                                            viewer::SceneUpdateJsonSchema(), "jsonschema"});
  dds::Inbox inbox;
  std::vector<std::unique_ptr<ViewChannel>> channels;
  for (const auto& name : topics) {
    const dds::TopicInfo& info = dds::FindTopic(name);
    channels.push_back(
        dds::WithTopicType(info.type_name, [&](auto tag) -> std::unique_ptr<ViewChannel> {
          using T = typename decltype(tag)::type;
          auto c = std::make_unique<TypedViewChannel<T>>();
          c->reader = participant.CreateReader<T>(info.name, &inbox, 64);
          c->channel =
              server.AddChannel({info.name, dds::kCdrMessageEncoding, info.type_name,
                                 dds::IdlSchemaText(info.type_name), dds::kIdlSchemaEncoding});
          c->scene = scene;
          return c;
        }));
  }
  std::printf("mapunc view: %zu topic(s) of domain %d on ws://%s:%u (%s)\n", topics.size(),
              opts.domain_id, address.c_str(), server.port(), viewer::kFoxgloveSubprotocol);
  std::fflush(stdout);

  const int64_t start = MonoNowNs();
  const int64_t end = duration_s > 0 ? start + static_cast<int64_t>(duration_s * 1e9) : INT64_MAX;
  int64_t next_report = start + 5'000'000'000LL;
  uint64_t forwarded = 0;
  while (!dds::ShutdownRequested() && MonoNowNs() < end) {
    inbox.WaitFor(std::chrono::milliseconds(50));
    for (auto& c : channels) forwarded += c->Forward(server);
    if (MonoNowNs() >= next_report) {
      const viewer::ServerStats s = server.Stats();
      uint64_t rejected = 0;
      for (const auto& c : channels) rejected += c->rejected;
      std::fprintf(stderr,
                   "mapunc view: %llu samples forwarded (%llu not drawn: rejected by the "
                   "adapters), %llu client(s), %llu sent, %llu dropped (slow clients)\n",
                   static_cast<unsigned long long>(forwarded),
                   static_cast<unsigned long long>(rejected),
                   static_cast<unsigned long long>(s.clients),
                   static_cast<unsigned long long>(s.messages_sent),
                   static_cast<unsigned long long>(s.messages_dropped));
      next_report += 5'000'000'000LL;
    }
  }
  return 0;
}

RegisterCommand reg("view", "serve the live topics to Foxglove Studio (WebSocket)", RunView);

}  // namespace
}  // namespace mapunc::tools
