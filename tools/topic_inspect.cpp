#include "tools/topic_inspect.hpp"

#include <yaml-cpp/yaml.h>

#include <chrono>
#include <cstdio>
#include <deque>
#include <map>
#include <sstream>
#include <utility>

#include "common/time.hpp"
#include "dds/participant.hpp"
#include "dds/shutdown.hpp"
#include "dds/topic_directory.hpp"
#include "dds/topic_naming.hpp"
#include "dds/topic_probe.hpp"
#include "dds/topic_registry.hpp"

namespace mapunc::tools {
namespace {

using std::chrono::milliseconds;
using std::chrono::nanoseconds;

std::string Keys(const YAML::Node& n) {
  std::string out;
  if (n.IsMap()) {
    for (auto it = n.begin(); it != n.end(); ++it)
      out += (out.empty() ? "" : ", ") + it->first.as<std::string>();
  } else if (n.IsSequence()) {
    out = n.size() ? "0.." + std::to_string(n.size() - 1) : "an empty list";
  } else {
    out = "none (a value)";
  }
  return out;
}

std::string Bytes(double b) {
  char buf[32];
  if (b >= 1e6)
    std::snprintf(buf, sizeof(buf), "%.2f MB", b / 1e6);
  else if (b >= 1e3)
    std::snprintf(buf, sizeof(buf), "%.2f KB", b / 1e3);
  else
    std::snprintf(buf, sizeof(buf), "%.0f B", b);
  return buf;
}

}  // namespace

std::string NormalizeTopic(const std::string& topic) {
  return !topic.empty() && topic[0] == '/' ? topic.substr(1) : topic;
}

std::string SelectYamlField(const std::string& yaml, const std::string& field) {
  YAML::Node node = YAML::Load(yaml);
  std::string path;
  std::stringstream parts(field);
  for (std::string part; std::getline(parts, part, '.');) {
    const std::string here = path.empty() ? "the message" : "'" + path + "'";
    YAML::Node next;
    if (node.IsSequence()) {
      char* end = nullptr;
      const long i = std::strtol(part.c_str(), &end, 10);
      if (end == part.c_str() || *end || i < 0 || static_cast<size_t>(i) >= node.size())
        throw ArgError("--field " + field + ": " + here + " is a list; '" + part +
                       "' is not an index of it (" + Keys(node) + ")");
      next = node[static_cast<size_t>(i)];
    } else if (node.IsMap() && node[part]) {
      next = node[part];
    } else {
      throw ArgError("--field " + field + ": " + here + " has no field '" + part +
                     "' (fields: " + Keys(node) + ")");
    }
    node = next;
    path += (path.empty() ? "" : ".") + part;
  }
  YAML::Emitter out;
  out << node;
  return std::string(out.c_str()) + "\n";
}

int RunTopicInfo(const std::string& topic, const Args& args, const dds::DdsOptions& options) {
  const dds::TopicInfo& t = dds::FindTopic(topic);  // throws naming an unknown topic
  dds::TopicDirectory directory;
  dds::Participant participant(options, "mapunc_topic_info", &directory);
  dds::SleepUnlessShutdown(nanoseconds(static_cast<int64_t>(args.Double("wait-s", 2.0) * 1e9)));
  const std::string wire = dds::WireTopicName(t.name, options.naming);
  std::printf("topic: %s\n", t.name.c_str());
  std::printf("type: %s\n", t.type_name.c_str());
  std::printf("on the wire (%s naming): %s, type %s\n", dds::TopicNamingName(options.naming),
              wire.c_str(), dds::WireTypeName(t.type_name, options.naming).c_str());
  if (t.nominal_rate_hz > 0)
    std::printf("rate: %.0f Hz\n", t.nominal_rate_hz);
  else
    std::printf("rate: event (on change)\n");
  std::printf("qos profiles: %s_writer / %s_reader (%s)\n", t.qos_profile.c_str(),
              t.qos_profile.c_str(), options.profiles_file.c_str());
  const auto publishers = directory.PublishersOf(wire);
  std::printf("publishers: %zu\n", publishers.size());
  for (const auto& p : publishers)
    std::printf("  - %s (writer %s)\n",
                p.participant_name.empty() ? "?" : p.participant_name.c_str(),
                p.writer_guid.c_str());
  return 0;
}

int RunTopicBw(const std::string& topic, const Args& args, const dds::DdsOptions& options) {
  const double window_s = args.Double("window-s", 10.0);
  const double duration_s = args.Double("duration-s", 0.0);
  if (!(window_s > 0)) throw ArgError("--window-s must be positive");
  dds::Participant participant(options, "mapunc_topic_bw");
  dds::Inbox inbox;
  auto probe = dds::TopicProbe::Create(participant, topic, &inbox, true);
  std::deque<std::pair<int64_t, size_t>> window;  // (receive mono ns, CDR bytes)
  size_t total_bytes = 0, total = 0;
  const int64_t start = MonoNowNs();
  int64_t next_print = start + 1'000'000'000;
  auto print = [&](const char* prefix) {
    if (window.size() < 2) {
      std::printf("%sno bandwidth yet (%zu sample(s))\n", prefix, window.size());
    } else {
      size_t bytes = 0, lo = SIZE_MAX, hi = 0;
      for (const auto& [t, b] : window) bytes += b, lo = std::min(lo, b), hi = std::max(hi, b);
      const double span_s = static_cast<double>(window.back().first - window.front().first) * 1e-9;
      std::printf(
          "%s%s/s from %zu messages\n\tmean: %s min: %s max: %s\n", prefix,
          Bytes(span_s > 0 ? static_cast<double>(bytes - window.front().second) / span_s : 0.0)
              .c_str(),
          window.size(), Bytes(static_cast<double>(bytes) / window.size()).c_str(),
          Bytes(static_cast<double>(lo)).c_str(), Bytes(static_cast<double>(hi)).c_str());
    }
    std::fflush(stdout);
  };
  dds::InstallShutdownHandlers();
  while (!dds::ShutdownRequested()) {
    inbox.WaitFor(milliseconds(50));
    while (auto s = probe->Take()) {
      window.emplace_back(s->receive_mono_ns, s->cdr_bytes);
      total_bytes += s->cdr_bytes;
      ++total;
    }
    const int64_t now = MonoNowNs();
    while (!window.empty() && now - window.front().first > static_cast<int64_t>(window_s * 1e9))
      window.pop_front();
    if (duration_s > 0 && now - start >= static_cast<int64_t>(duration_s * 1e9)) break;
    if (now >= next_print) {
      print("");
      next_print += 1'000'000'000;
    }
  }
  print("final: ");
  std::printf("%s: %zu messages, %s in %.1f s\n", topic.c_str(), total,
              Bytes(static_cast<double>(total_bytes)).c_str(),
              static_cast<double>(MonoNowNs() - start) * 1e-9);
  return total >= 2 ? 0 : 1;
}

}  // namespace mapunc::tools
