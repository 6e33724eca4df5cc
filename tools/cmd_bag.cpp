// `mapunc bag info|play FILE`: what a recording holds, and replaying it onto
// DDS. Both read either format `mapunc record` / `mapunc run` write — the
// SQLite bag (.db3) and MCAP (.mcap) — told apart by the file's first bytes.
#include <cstdio>
#include <ctime>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "bridge/pacer.hpp"
#include "common/args.hpp"
#include "common/time.hpp"
#include "dds/dds_options.hpp"
#include "dds/mcap_recording.hpp"
#include "dds/participant.hpp"
#include "dds/recording_player.hpp"
#include "dds/shutdown.hpp"
#include "dds/topic_registry.hpp"
#include "recording/recording_file.hpp"
#include "tools/command_registry.hpp"
#include "tools/topic_list.hpp"

namespace mapunc::tools {
namespace {

using nlohmann::json;

constexpr const char* kUsage =
    "usage: mapunc bag <info|play> FILE [options]\n"
    "\n"
    "FILE is a recording of `mapunc record` or `mapunc run`: the SQLite bag (.db3) or\n"
    "the MCAP file (.mcap).\n"
    "\n"
    "  info FILE            topics, types, message counts, rates, QoS and duration\n"
    "      --json             the same as JSON\n"
    "  play FILE            publishes the recording onto DDS, each topic with the writer\n"
    "                       QoS of its role, paced by the recorded receive times\n"
    "      --rate R           speed: 1 recorded pace (default), 2 twice as fast, 0 flat out\n"
    "      --topics LIST      comma-separated topics to play (default: every recorded\n"
    "                         topic the registry knows)\n"
    "      --wait-for-subscribers-s S  first wait up to S s until every writer has a\n"
    "                         reader (default 0: start at once)\n"
    "\n"
    "play's DDS options:\n";

std::string UtcTime(int64_t ns) {
  const std::time_t t = static_cast<std::time_t>(ns / 1'000'000'000LL);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[48];
  std::strftime(buf, sizeof(buf), "%Y-%m-%dT%H:%M:%S", &tm);
  char frac[16];
  std::snprintf(frac, sizeof(frac), ".%03lldZ",
                static_cast<long long>((ns % 1'000'000'000LL) / 1'000'000LL));
  return std::string(buf) + frac;
}

double RateHz(const RecordedTopic& t) {
  return MeanRateHz(static_cast<uint64_t>(t.messages), t.first_ns, t.last_ns);
}

// The QoS a topic was recorded with: the MCAP channel's, else its registry role.
std::string QosOf(const RecordedTopic& t) {
  if (auto it = t.metadata.find(dds::kMcapQosKey); it != t.metadata.end()) {
    auto role = t.metadata.find(dds::kMcapQosRoleKey);
    return it->second + (role != t.metadata.end() ? " (role " + role->second + ")" : "");
  }
  for (const auto& r : dds::AllTopics())
    if (r.name == t.name) return "role " + r.qos_profile + " (registry)";
  return "-";
}

int RunInfo(const std::string& path, const Args& args) {
  const RecordingInfo info = InspectRecording(path);
  if (args.Has("json")) {
    json j;
    j["file"] = path;
    j["format"] = RecordingFormatName(info.format);
    j["complete"] = info.complete;
    j["messages"] = info.messages;
    j["duration_s"] = info.DurationS();
    j["start_ns"] = info.start_ns;
    j["end_ns"] = info.end_ns;
    j["topics"] = json::array();
    for (const auto& t : info.topics)
      j["topics"].push_back({{"name", t.name},
                             {"type", t.type},
                             {"encoding", t.encoding},
                             {"schema_encoding", t.schema_encoding},
                             {"messages", t.messages},
                             {"rate_hz", RateHz(t)},
                             {"qos", QosOf(t)},
                             {"metadata", t.metadata}});
    std::printf("%s\n", j.dump(2).c_str());
    return 0;
  }
  std::printf("file:      %s\n", path.c_str());
  std::printf("format:    %s%s\n", RecordingFormatName(info.format),
              info.complete ? "" : " (incomplete: no footer, the recorder was stopped hard)");
  std::printf("messages:  %lld\n", static_cast<long long>(info.messages));
  std::printf("duration:  %.3f s", info.DurationS());
  if (info.messages > 0)
    std::printf("  (%s .. %s)", UtcTime(info.start_ns).c_str(), UtcTime(info.end_ns).c_str());
  std::printf("\n\n%-32s %-36s %9s %8s  %s\n", "topic", "type", "messages", "rate_hz", "qos");
  for (const auto& t : info.topics)
    std::printf("%-32s %-36s %9lld %8.2f  %s\n", t.name.c_str(), t.type.c_str(),
                static_cast<long long>(t.messages), RateHz(t), QosOf(t).c_str());
  return 0;
}

// Thrown from inside the file scan to stop a replay early (Ctrl-C).
struct StopReplay {};

// The recorded topics to play: those asked for (each must be recorded and
// registered), else every recorded topic the registry knows.
std::vector<std::string> TopicsToPlay(const RecordingInfo& info, const Args& args,
                                      const std::string& path) {
  std::set<std::string> recorded;
  for (const auto& t : info.topics) {
    recorded.insert(t.name);
    const dds::TopicInfo* reg = nullptr;
    for (const auto& r : dds::AllTopics())
      if (r.name == t.name) reg = &r;
    if (reg && !t.type.empty() && reg->type_name != t.type)
      throw std::runtime_error(path + ": topic " + t.name + " recorded as " + t.type +
                               " but registered as " + reg->type_name);
  }
  std::vector<std::string> out;
  if (args.Has("topics")) {
    for (const auto& t : SplitTopicList(args.Get("topics"))) {
      dds::FindTopic(t);  // unknown: stop now, naming it
      if (!recorded.count(t)) throw ArgError("--topics: " + t + " is not in " + path);
      out.push_back(t);
    }
    if (out.empty()) throw ArgError("--topics: no topic given");
    return out;
  }
  for (const auto& t : info.topics) {
    try {
      dds::FindTopic(t.name);
      out.push_back(t.name);
    } catch (const std::out_of_range&) {
      std::fprintf(stderr, "mapunc bag play: %s is not a registered topic; not played\n",
                   t.name.c_str());
    }
  }
  return out;
}

int RunPlay(const std::string& path, const Args& args) {
  const double rate = args.Double("rate", 1.0);
  if (!(rate >= 0.0)) throw ArgError("--rate must be >= 0");
  const double wait_s = args.Double("wait-for-subscribers-s", 0.0);
  if (!(wait_s >= 0.0)) throw ArgError("--wait-for-subscribers-s must be >= 0");
  const RecordingInfo info = InspectRecording(path);
  const std::vector<std::string> topics = TopicsToPlay(info, args, path);
  if (topics.empty()) throw std::runtime_error(path + ": no registered topic to play");

  dds::DdsOptions opts = dds::LocalDdsOptions();
  dds::ApplyDdsArgs(opts, args);
  dds::InstallShutdownHandlers();
  dds::Participant participant(opts, "mapunc_bag_play");
  dds::RecordingPlayer player(participant, topics);
  if (wait_s > 0 &&
      !player.WaitForSubscribers(std::chrono::milliseconds(static_cast<int64_t>(wait_s * 1000))))
    std::fprintf(stderr,
                 "mapunc bag play: not every topic has a subscriber after %.1f s; "
                 "playing anyway\n",
                 wait_s);
  std::fprintf(stderr, "mapunc bag play: %s (%zu topic(s), %.1f s recorded) on domain %d, %s\n",
               path.c_str(), topics.size(), info.DurationS(), opts.domain_id,
               rate > 0 ? ("rate " + std::to_string(rate)).c_str() : "flat out");

  bridge::Pacer pacer(rate, [](std::chrono::nanoseconds d) { return dds::SleepUnlessShutdown(d); });
  bool anchored = false;
  uint64_t published = 0, failed = 0;
  const int64_t start = MonoNowNs();
  int64_t next_report = start + 2'000'000'000LL;
  try {
    ForEachRecordedMessage(path, topics, [&](const BagMessage& m) {
      if (!anchored) {
        pacer.Reanchor(m.receive_time_ns);
        anchored = true;
      }
      if (!pacer.WaitFor(m.receive_time_ns) || dds::ShutdownRequested()) throw StopReplay{};
      if (player.Publish(m.topic, m.data))
        ++published;
      else
        ++failed;
      if (MonoNowNs() >= next_report) {
        std::fprintf(stderr, "mapunc bag play: %.0f s, %llu messages\n",
                     (MonoNowNs() - start) / 1e9, static_cast<unsigned long long>(published));
        next_report += 2'000'000'000LL;
      }
    });
  } catch (const StopReplay&) {
    std::fprintf(stderr, "mapunc bag play: stopped\n");
  }
  // Reliable readers get the last samples before the writers go away.
  player.WaitForAcknowledgments(std::chrono::milliseconds(2000));

  std::printf("%-32s %9s %8s %11s %12s %8s\n", "topic", "published", "rate_hz", "undecodable",
              "write_failed", "matched");
  for (const auto& s : player.Stats())
    std::printf("%-32s %9llu %8.2f %11llu %12llu %8llu\n", s.topic.c_str(),
                static_cast<unsigned long long>(s.published), s.RateHz(),
                static_cast<unsigned long long>(s.undecodable),
                static_cast<unsigned long long>(s.write_failures),
                static_cast<unsigned long long>(s.matched));
  std::fprintf(stderr, "mapunc bag play: %llu messages published in %.1f s (%llu not)\n",
               static_cast<unsigned long long>(published), (MonoNowNs() - start) / 1e9,
               static_cast<unsigned long long>(failed));
  return failed == 0 ? 0 : 1;
}

int RunBag(int argc, char** argv) {
  std::vector<std::string> value_flags = {"rate", "topics", "wait-for-subscribers-s"};
  value_flags.insert(value_flags.end(), dds::kDdsValueFlags.begin(), dds::kDdsValueFlags.end());
  Args args(argc, argv, value_flags, {"json"});
  if (args.Help()) {
    std::printf("%s%s", kUsage, dds::kDdsFlagsHelp);
    return 0;
  }
  const auto& pos = args.Positional();
  if (pos.empty()) throw ArgError("missing subcommand (info or play)");
  if (pos.size() < 2) throw ArgError("missing FILE");
  if (pos.size() > 2) throw ArgError("unexpected argument '" + pos[2] + "'");
  if (pos[0] == "info") return RunInfo(pos[1], args);
  if (pos[0] == "play") return RunPlay(pos[1], args);
  throw ArgError("unknown subcommand '" + pos[0] + "' (info or play)");
}

RegisterCommand reg("bag", "what a recording holds (info); replay it onto DDS (play)", RunBag);

}  // namespace
}  // namespace mapunc::tools
