// `mapunc record`: subscribes to registered topics and stores every sample's
// CDR bytes, with topic, type, receive time and header stamp, in a ROS 2
// bag-layout SQLite file (recording/bag.hpp) and the same messages in an MCAP
// file beside it (dds/mcap_recording.hpp) that Foxglove and other MCAP tools
// decode. Stops on SIGINT/SIGTERM or after --duration-s, flushing and
// completing both files either way.
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "common/args.hpp"
#include "common/time.hpp"
#include "dds/bag_io.hpp"
#include "dds/dds_options.hpp"
#include "dds/mcap_recording.hpp"
#include "dds/participant.hpp"
#include "dds/shutdown.hpp"
#include "dds/topic_registry.hpp"
#include "recording/bag.hpp"
#include "tools/command_registry.hpp"
#include "tools/topic_list.hpp"

namespace mapunc::tools {
namespace {

constexpr const char* kHelp =
    "usage: mapunc record --topics T1,T2,... --out FILE [--mcap FILE] [--duration-s S]\n"
    "                     [--domain-id N]\n"
    "\n"
    "Records registered topics (see `mapunc topic list`; `--topics all` for every one)\n"
    "into FILE, an SQLite database in the ROS 2 bag layout (tables topics, messages,\n"
    "plus message_stamps with each sample's header stamp), and into an MCAP file\n"
    "(omgidl schemas, cdr messages, QoS in the channel metadata) that Foxglove opens.\n"
    "Stops after S seconds (default: until Ctrl-C / SIGTERM) and completes both files.\n"
    "\n"
    "options:\n"
    "  --topics LIST                  comma-separated topic names, or `all`\n"
    "  --out FILE                     the recording (created or overwritten)\n"
    "  --mcap FILE                    the MCAP copy (default: FILE with .db3 replaced by .mcap)\n"
    "  --duration-s S                 stop after S seconds (default: run until signalled)\n"
    "  --queue N                      samples buffered per topic between drains (default 512)\n";

int RunRecord(int argc, char** argv) {
  std::vector<std::string> value_flags = {"topics", "out", "mcap", "duration-s", "queue"};
  value_flags.insert(value_flags.end(), dds::kDdsValueFlags.begin(), dds::kDdsValueFlags.end());
  Args args(argc, argv, value_flags, {});
  if (args.Help()) {
    std::printf("%s%s", kHelp, dds::kDdsFlagsHelp);
    return 0;
  }
  const std::vector<std::string> topics = SplitTopicList(args.Required("topics"));
  if (topics.empty()) throw ArgError("--topics: no topic given");
  for (const auto& t : topics) dds::FindTopic(t);  // unknown topic: stop now, naming it
  const std::string out = args.Required("out");
  const std::string mcap_path = args.Get("mcap", dds::McapPathBeside(out));
  if (mcap_path == out) throw ArgError("--mcap must differ from --out");
  const double duration_s = args.Double("duration-s", 0.0);
  const int queue = args.Int("queue", 512);
  if (duration_s < 0.0) throw ArgError("--duration-s must be >= 0");
  if (queue < 1) throw ArgError("--queue must be >= 1");

  dds::DdsOptions opts = dds::LocalDdsOptions();
  dds::ApplyDdsArgs(opts, args);
  dds::InstallShutdownHandlers();

  BagWriter bag(out);
  dds::McapRecording mcap(mcap_path);
  dds::Participant participant(opts, "mapunc_record");
  dds::BagRecorder recorder(participant, bag, topics, static_cast<size_t>(queue), &mcap);
  std::fprintf(stderr, "mapunc record: %zu topic(s) on domain %d into %s and %s\n", topics.size(),
               opts.domain_id, out.c_str(), mcap_path.c_str());

  const int64_t start = MonoNowNs();
  const int64_t end = duration_s > 0 ? start + static_cast<int64_t>(duration_s * 1e9) : INT64_MAX;
  int64_t next_report = start + 2'000'000'000LL;
  uint64_t total = 0;
  while (!dds::ShutdownRequested() && MonoNowNs() < end) {
    total += recorder.Poll(std::chrono::milliseconds(50));
    if (MonoNowNs() >= next_report) {
      bag.Flush();  // a killed recorder keeps everything up to here
      mcap.Flush();
      std::fprintf(stderr, "mapunc record: %.0f s, %llu messages\n", (MonoNowNs() - start) / 1e9,
                   static_cast<unsigned long long>(total));
      next_report += 2'000'000'000LL;
    }
  }
  total += recorder.Poll(std::chrono::milliseconds(0));
  bag.Flush();
  if (!mcap.Close()) std::fprintf(stderr, "mapunc record: %s is incomplete\n", mcap_path.c_str());

  const double elapsed_s = (MonoNowNs() - start) / 1e9;
  std::printf("%-32s %9s %8s %8s %8s\n", "topic", "messages", "rate_hz", "dropped", "lost");
  for (const auto& s : recorder.Stats())
    std::printf("%-32s %9llu %8.2f %8llu %8llu\n", s.topic.c_str(),
                static_cast<unsigned long long>(s.written), s.RateHz(),
                static_cast<unsigned long long>(s.dropped_queue_full + s.write_failures),
                static_cast<unsigned long long>(s.samples_lost));
  std::fprintf(stderr, "mapunc record: %llu messages in %.1f s written to %s and %s\n",
               static_cast<unsigned long long>(total), elapsed_s, out.c_str(), mcap_path.c_str());
  return 0;
}

RegisterCommand reg("record", "record DDS topics into an SQLite bag and an MCAP file", RunRecord);

}  // namespace
}  // namespace mapunc::tools
