// `mapunc topic list|info|hz|bw|echo|pub-test|pub-bad`: look at the live DDS graph,
// like `ros2 topic`, for the topics of the registry (dds/topic_registry.cpp),
// and send malformed samples (dds/bad_samples.hpp) to see a service refuse them.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <deque>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <set>
#include <stdexcept>
#include <string>
#include <thread>
#include <type_traits>
#include <vector>

#include "common/args.hpp"
#include "common/time.hpp"
#include "dds/bad_samples.hpp"
#include "dds/dds_options.hpp"
#include "dds/participant.hpp"
#include "dds/shutdown.hpp"
#include "dds/topic_directory.hpp"
#include "dds/topic_probe.hpp"
#include "dds/topic_registry.hpp"
#include "tools/command_registry.hpp"
#include "tools/topic_inspect.hpp"

namespace mapunc::tools {
namespace {

using std::chrono::milliseconds;
using std::chrono::nanoseconds;

const char* const kUsage =
    "usage: mapunc topic <list|info|hz|bw|echo|pub-test|pub-bad> [TOPIC] [options]\n"
    "(TOPIC as in `mapunc topic list`; a leading '/' as ROS 2 writes it is accepted)\n"
    "\n"
    "  list                 registered topics and the participants publishing them now\n"
    "      --wait-s S         discovery time before printing (default 2)\n"
    "  info TOPIC           type, names on the wire, rate, QoS profiles, publishers now\n"
    "      --wait-s S         discovery time before printing (default 2)\n"
    "  hz TOPIC             measured receive rate, printed every second\n"
    "      --window-s S       sliding window the rate is measured over (default 10)\n"
    "      --duration-s S     stop after S seconds and print the final figure (default: run)\n"
    "  bw TOPIC             measured bandwidth (serialized bytes per second), every second\n"
    "      --window-s S       sliding window (default 10)\n"
    "      --duration-s S     stop after S seconds and print the final figure (default: run)\n"
    "  echo TOPIC           samples as a YAML stream (one document per sample, '---'\n"
    "                       between; sequences over 8 as {size, first, last}, bytes by size)\n"
    "      --field PATH       print only this field (header.stamp_ns, elements.0.score)\n"
    "      --once             stop after one sample (as --count 1)\n"
    "      --count N          stop after N samples (default: run)\n"
    "      --timeout-s S      fail if no sample arrives within S seconds (default: wait)\n"
    "  pub-test TOPIC       publish synthetic samples of the topic's type\n"
    "      --rate HZ          publishing rate (required)\n"
    "      --count N          stop after N samples (default: run)\n"
    "      --duration-s S     stop after S seconds (default: run)\n"
    "  pub-bad              publish malformed samples, one case (each is counted by the\n"
    "                       subscribing service under the reason key shown in brackets)\n"
    "      --topic T          input topic (camera images, camera_rig, ego_state, tracks, map)\n"
    "      --case C           what is wrong (below)\n"
    "      --count N          bad samples to send (default 1), each after a good one\n"
    "      --rate HZ          good + bad pairs per second (default 10)\n"
    "      --width W --height H  camera image size (default 1600x900, the rig's)\n"
    "\n"
    "common options:\n";

std::string BadCasesHelp() {
  std::string out = "\npub-bad cases:\n";
  const char* const kTopics[] = {"mapunc/camera/<CH>/image", "mapunc/camera_rig",
                                 "mapunc/ego_state", "mapunc/tracks", "mapunc/map"};
  const dds::BadTarget kTargets[] = {dds::BadTarget::kCameraImage, dds::BadTarget::kCameraRig,
                                     dds::BadTarget::kEgoState, dds::BadTarget::kTrackedObjects,
                                     dds::BadTarget::kMap};
  for (int t = 0; t < 5; ++t) {
    out += std::string("  ") + kTopics[t] + "\n";
    for (const auto& c : dds::AllBadCases()) {
      if (c.target != kTargets[t]) continue;
      char line[160];
      std::snprintf(line, sizeof(line), "    %-18s %s [%s]\n", c.name, c.what, c.reason);
      out += line;
    }
  }
  return out;
}

std::vector<std::string> ValueFlags() {
  std::vector<std::string> f = {"wait-s", "window-s", "duration-s", "count",  "timeout-s", "rate",
                                "topic",  "case",     "width",      "height", "field"};
  f.insert(f.end(), dds::kDdsValueFlags.begin(), dds::kDdsValueFlags.end());
  return f;
}

dds::DdsOptions Options(const Args& args) {
  dds::DdsOptions o = dds::LocalDdsOptions();  // found from the cwd or the executable
  dds::ApplyDdsArgs(o, args);
  return o;
}

// --- pub-bad ---------------------------------------------------------------------------

// A good camera frame as the bridge sends it: a textured JPEG of the rig's size.
void GoodJpegFrame(msg::CameraImage& m, uint32_t i, int width, int height) {
  cv::Mat img(height, width, CV_8UC3);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x)
      img.at<cv::Vec3b>(y, x) =
          cv::Vec3b(static_cast<uint8_t>((x * 7 + i) % 251), static_cast<uint8_t>((y * 5) % 241),
                    static_cast<uint8_t>(((x ^ y) * 3) % 239));
  std::vector<uint8_t> jpeg;
  cv::imencode(".jpg", img, jpeg, {cv::IMWRITE_JPEG_QUALITY, 85});
  m.encoding("jpeg");
  m.width_px(static_cast<uint32_t>(width));
  m.height_px(static_cast<uint32_t>(height));
  m.data(std::move(jpeg));
}

template <class T>
int PublishBad(dds::Participant& participant, const std::string& topic, const dds::BadCase& c,
               int count, double rate, int width, int height) {
  auto writer = participant.CreateWriter<T>(topic);
  writer->WaitForMatch(1, std::chrono::seconds(5));  // a late subscriber still gets later pairs
  const auto period = std::chrono::duration<double>(1.0 / rate);
  int refused = 0;
  for (int i = 0; i < count && !dds::ShutdownRequested(); ++i) {
    T good;
    dds::FillSynthetic(good, static_cast<uint32_t>(i), topic);
    if constexpr (std::is_same_v<T, msg::CameraImage>)
      GoodJpegFrame(good, static_cast<uint32_t>(i), width, height);
    // The good sample first: stamp cases are bad against the stream, and a
    // subscriber sees the bad one among good ones, as it would on a vehicle.
    if (!writer->Write(good)) ++refused;
    T bad = good;
    dds::Spoil(c, good.header().stamp_ns(), &bad);
    if (!writer->Write(bad)) ++refused;
    dds::SleepUnlessShutdown(std::chrono::duration_cast<nanoseconds>(period));
  }
  std::this_thread::sleep_for(milliseconds(500));  // reliable topics: let the last pair out
  std::printf(
      "%s: %d bad sample(s) of case %s sent, each after a good one (%d refused); a "
      "subscriber counts them as \"%s\"\n",
      topic.c_str(), count, c.name, refused, c.reason);
  return refused == 0 ? 0 : 1;
}

int RunPubBad(const Args& args) {
  const std::string topic = args.Required("topic");
  dds::FindTopic(topic);  // unknown topic: stop now, naming it
  const dds::BadCase* c = nullptr;
  try {
    c = &dds::FindBadCase(topic, args.Required("case"));
  } catch (const std::invalid_argument& e) {
    throw ArgError(e.what());
  }
  const int count = args.Int("count", 1);
  const double rate = args.Double("rate", 10.0);
  const int width = args.Int("width", 1600), height = args.Int("height", 900);
  if (count < 1) throw ArgError("--count must be >= 1");
  if (!(rate > 0 && rate <= 1000)) throw ArgError("--rate must be in (0, 1000]");
  if (width < 16 || height < 16 || width > 1600 || height > 900)
    throw ArgError("--width/--height must be within 16x16..1600x900");
  dds::Participant participant(Options(args), "mapunc_topic_pub_bad");
  dds::InstallShutdownHandlers();
  switch (c->target) {
    case dds::BadTarget::kCameraImage:
      return PublishBad<msg::CameraImage>(participant, topic, *c, count, rate, width, height);
    case dds::BadTarget::kCameraRig:
      return PublishBad<msg::CameraRig>(participant, topic, *c, count, rate, width, height);
    case dds::BadTarget::kEgoState:
      return PublishBad<msg::EgoState>(participant, topic, *c, count, rate, width, height);
    case dds::BadTarget::kTrackedObjects:
      return PublishBad<msg::TrackedObjects>(participant, topic, *c, count, rate, width, height);
    case dds::BadTarget::kMap:
      break;
  }
  return PublishBad<msg::ProbVectorMap>(participant, topic, *c, count, rate, width, height);
}

std::string TopicArg(const Args& args) {
  if (args.Positional().size() < 2) throw ArgError("missing TOPIC (see `mapunc topic list`)");
  return NormalizeTopic(args.Positional()[1]);
}

// Converts a monotonic receive time to wall-clock ns (source timestamps are wall clock).
int64_t MonoToWall(int64_t mono_ns) { return mono_ns + (WallNowNs() - MonoNowNs()); }

// --- list ----------------------------------------------------------------------

int RunList(const Args& args) {
  dds::TopicDirectory directory;
  const dds::DdsOptions options = Options(args);
  dds::Participant participant(options, "mapunc_topic_list", &directory);
  dds::SleepUnlessShutdown(nanoseconds(static_cast<int64_t>(args.Double("wait-s", 2.0) * 1e9)));

  std::map<std::string, dds::TopicDirectory::Topic> live;
  for (auto& t : directory.Topics()) live[t.name] = t;
  std::printf("%-36s %-36s %7s  %-13s %s\n", "TOPIC", "TYPE", "RATE_HZ", "QOS_ROLE", "PUBLISHERS");
  for (const auto& t : dds::AllTopics()) {
    std::string pubs;
    // Discovery sees the wire names (rt/... under ros2 naming).
    auto it = live.find(dds::WireTopicName(t.name, options.naming));
    if (it != live.end()) {
      std::map<std::string, int> by_name;
      for (const auto& p : it->second.publishers)
        ++by_name[p.participant_name.empty() ? "?" : p.participant_name];
      for (const auto& [name, n] : by_name)
        pubs += (pubs.empty() ? "" : ", ") + name + (n > 1 ? " x" + std::to_string(n) : "");
      if (it->second.type_name != dds::WireTypeName(t.type_name, options.naming))
        pubs += "  (TYPE MISMATCH: " + it->second.type_name + ")";
      live.erase(it);
    }
    char rate[16];
    if (t.nominal_rate_hz > 0)
      std::snprintf(rate, sizeof(rate), "%.0f", t.nominal_rate_hz);
    else
      std::snprintf(rate, sizeof(rate), "event");
    std::printf("%-36s %-36s %7s  %-13s %s\n", t.name.c_str(), t.type_name.c_str(), rate,
                t.qos_profile.c_str(), pubs.empty() ? "-" : pubs.c_str());
  }
  if (!live.empty()) {
    std::printf("\nnot in the registry:\n");
    for (const auto& [name, t] : live)
      std::printf("  %-34s %-36s %zu writer(s)\n", name.c_str(), t.type_name.c_str(),
                  t.publishers.size());
  }
  return 0;
}

// --- hz --------------------------------------------------------------------------

struct RateFigures {
  size_t samples = 0;
  double rate_hz = 0.0, min_s = 0.0, max_s = 0.0, std_s = 0.0;
};

RateFigures Rate(const std::deque<int64_t>& t_ns) {
  RateFigures f;
  f.samples = t_ns.size();
  if (t_ns.size() < 2) return f;
  const double span_s = static_cast<double>(t_ns.back() - t_ns.front()) * 1e-9;
  f.rate_hz = span_s > 0 ? static_cast<double>(t_ns.size() - 1) / span_s : 0.0;
  double sum = 0, sum2 = 0;
  f.min_s = 1e300;
  for (size_t i = 1; i < t_ns.size(); ++i) {
    const double d = static_cast<double>(t_ns[i] - t_ns[i - 1]) * 1e-9;
    f.min_s = std::min(f.min_s, d);
    f.max_s = std::max(f.max_s, d);
    sum += d;
    sum2 += d * d;
  }
  const double n = static_cast<double>(t_ns.size() - 1);
  const double mean = sum / n;
  f.std_s = std::sqrt(std::max(0.0, sum2 / n - mean * mean));
  return f;
}

int RunHz(const Args& args) {
  const std::string topic = TopicArg(args);
  const double window_s = args.Double("window-s", 10.0);
  const double duration_s = args.Double("duration-s", 0.0);
  if (window_s <= 0) throw ArgError("--window-s must be positive");
  dds::Participant participant(Options(args), "mapunc_topic_hz");
  dds::Inbox inbox;
  auto probe = dds::TopicProbe::Create(participant, topic, &inbox, false);

  std::deque<int64_t> times;  // receive times in the window (monotonic ns)
  std::deque<double> latency_ms;
  size_t total = 0;
  const int64_t start = MonoNowNs();
  int64_t next_print = start + 1'000'000'000;
  auto print = [&](const char* prefix) {
    const RateFigures f = Rate(times);
    if (f.samples < 2) {
      std::printf("%sno rate yet (%zu sample(s))\n", prefix, f.samples);
    } else {
      std::vector<double> l(latency_ms.begin(), latency_ms.end());
      std::sort(l.begin(), l.end());
      std::printf(
          "%saverage rate: %.3f Hz\n\tmin: %.4fs max: %.4fs std dev: %.5fs window: %zu"
          "  latency p50: %.3f ms\n",
          prefix, f.rate_hz, f.min_s, f.max_s, f.std_s, f.samples, l[l.size() / 2]);
    }
    std::fflush(stdout);
  };
  dds::InstallShutdownHandlers();
  while (!dds::ShutdownRequested()) {
    inbox.WaitFor(milliseconds(50));
    while (auto s = probe->Take()) {
      times.push_back(s->receive_mono_ns);
      latency_ms.push_back(
          static_cast<double>(MonoToWall(s->receive_mono_ns) - s->source_timestamp_ns) * 1e-6);
      ++total;
    }
    const int64_t now = MonoNowNs();
    while (!times.empty() && now - times.front() > static_cast<int64_t>(window_s * 1e9)) {
      times.pop_front();
      latency_ms.pop_front();
    }
    if (duration_s > 0 && now - start >= static_cast<int64_t>(duration_s * 1e9)) break;
    if (now >= next_print) {
      print("");
      next_print += 1'000'000'000;
    }
  }
  const dds::EndpointStats st = probe->Stats();
  print("final: ");
  std::printf("%s: %zu samples in %.1f s, lost %llu, deadline misses %llu\n", topic.c_str(), total,
              static_cast<double>(MonoNowNs() - start) * 1e-9,
              static_cast<unsigned long long>(st.samples_lost + st.dropped_queue_full),
              static_cast<unsigned long long>(st.deadline_misses));
  return total >= 2 ? 0 : 1;
}

// --- echo ---------------------------------------------------------------------------

int RunEcho(const Args& args) {
  const std::string topic = TopicArg(args);
  const int count = args.Has("once") ? 1 : args.Int("count", 0);
  const double timeout_s = args.Double("timeout-s", 0.0);
  const std::string field = args.Get("field");
  dds::Participant participant(Options(args), "mapunc_topic_echo");
  dds::Inbox inbox;
  auto probe = dds::TopicProbe::Create(participant, topic, &inbox, true);
  dds::InstallShutdownHandlers();
  const int64_t start = MonoNowNs();
  int shown = 0;
  // A YAML stream: a comment saying where the sample came from, the sample, "---".
  while (!dds::ShutdownRequested() && (count <= 0 || shown < count)) {
    inbox.WaitFor(milliseconds(100));
    while (auto s = probe->Take()) {
      const double latency_ms =
          static_cast<double>(MonoToWall(s->receive_mono_ns) - s->source_timestamp_ns) * 1e-6;
      const std::string body = field.empty() ? s->text : SelectYamlField(s->text, field);
      std::printf("# %s seq %u from %s, %zu bytes CDR, %.3f ms after writing\n%s---\n",
                  topic.c_str(), s->seq, s->producer.c_str(), s->cdr_bytes, latency_ms,
                  body.c_str());
      std::fflush(stdout);
      if (count > 0 && ++shown >= count) break;
      if (count <= 0) ++shown;
    }
    if (shown == 0 && timeout_s > 0 &&
        MonoNowNs() - start > static_cast<int64_t>(timeout_s * 1e9)) {
      std::fprintf(stderr,
                   "mapunc topic echo: nothing on %s within %.1f s (%zu writer(s) matched)\n",
                   topic.c_str(), timeout_s, probe->Matched());
      return 1;
    }
  }
  return 0;
}

// --- pub-test --------------------------------------------------------------------------

int RunPubTest(const Args& args) {
  const std::string topic = TopicArg(args);
  const double rate = std::stod(args.Required("rate"));
  if (!(rate > 0 && rate <= 1000)) throw ArgError("--rate must be in (0, 1000]");
  const int count = args.Int("count", 0);
  const double duration_s = args.Double("duration-s", 0.0);
  dds::Participant participant(Options(args), "mapunc_topic_pub_test");
  auto pub = dds::SyntheticPublisher::Create(participant, topic);
  dds::InstallShutdownHandlers();

  using clock = std::chrono::steady_clock;
  const auto period =
      std::chrono::duration_cast<clock::duration>(std::chrono::duration<double>(1.0 / rate));
  const auto start = clock::now();
  auto next = start;
  auto next_report = start + std::chrono::seconds(1);
  uint32_t i = 0;
  size_t failures = 0;
  while (!dds::ShutdownRequested()) {
    if (count > 0 && i >= static_cast<uint32_t>(count)) break;
    if (duration_s > 0 && clock::now() - start >= std::chrono::duration<double>(duration_s)) break;
    if (!pub->Publish(i)) ++failures;
    ++i;
    // A fixed schedule (not sleep(period) after the work) keeps the mean rate exact.
    next += period;
    const auto now = clock::now();
    if (next > now) dds::SleepUnlessShutdown(next - now);
    if (clock::now() >= next_report) {
      std::printf("%s: published %u, matched %zu\n", topic.c_str(), i, pub->Matched());
      std::fflush(stdout);
      next_report += std::chrono::seconds(1);
    }
  }
  std::printf("%s: published %u (%zu refused)\n", topic.c_str(), i, failures);
  return failures == 0 ? 0 : 1;
}

int Run(int argc, char** argv) {
  Args args(argc, argv, ValueFlags(), {"once"});
  if (args.Help() || args.Positional().empty()) {
    std::fputs(kUsage, args.Help() ? stdout : stderr);
    std::fputs(dds::kDdsFlagsHelp, args.Help() ? stdout : stderr);
    std::fputs(BadCasesHelp().c_str(), args.Help() ? stdout : stderr);
    return args.Help() ? 0 : 2;
  }
  const std::string sub = args.Positional()[0];
  if (sub == "list") return RunList(args);
  if (sub == "hz") return RunHz(args);
  if (sub == "echo") return RunEcho(args);
  if (sub == "info") return RunTopicInfo(TopicArg(args), args, Options(args));
  if (sub == "bw") return RunTopicBw(TopicArg(args), args, Options(args));
  if (sub == "pub-test") return RunPubTest(args);
  if (sub == "pub-bad") return RunPubBad(args);
  throw ArgError("unknown topic command '" + sub +
                 "' (list, info, hz, bw, echo, pub-test, pub-bad)");
}

RegisterCommand reg("topic", "list topics and publishers, measure rates, echo, publish test data",
                    Run);

}  // namespace
}  // namespace mapunc::tools
