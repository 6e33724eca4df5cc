#include "bridge/replay_summary.hpp"

#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

namespace mapunc::bridge {

uint64_t ReplaySummary::Messages(const std::string& topic) const {
  auto it = messages_.find(topic);
  return it == messages_.end() ? 0 : it->second;
}

std::string ReplaySummary::ToJson() const {
  nlohmann::ordered_json j;
  j["realtime_factor"] = RealtimeFactor();
  j["skipped"] = skipped_;
  j["messages"] = nlohmann::ordered_json::object();
  j["rates_hz"] = nlohmann::ordered_json::object();           // achieved, wall clock
  j["recorded_rates_hz"] = nlohmann::ordered_json::object();  // per recorded second
  for (const auto& [topic, n] : messages_) {
    j["messages"][topic] = n;
    j["rates_hz"][topic] = wall_s_ > 0 ? n / wall_s_ : 0.0;
    j["recorded_rates_hz"][topic] = sim_s_ > 0 ? n / sim_s_ : 0.0;
  }
  j["skipped_by_reason"] = skipped_by_reason_;
  j["requested_rate"] = requested_rate_;
  j["recorded_duration_s"] = sim_s_;
  j["wall_duration_s"] = wall_s_;
  j["lockstep"] = {{"answers", lockstep_answers_}, {"timeouts", lockstep_timeouts_}};
  j["scenes"] = scenes_;
  return j.dump(2);
}

std::string ReplaySummary::ToText() const {
  std::ostringstream os;
  char buf[256];
  std::snprintf(buf, sizeof(buf),
                "replayed %zu scene(s): %.1f s recorded in %.1f s wall (x%.2f real time)\n",
                scenes_.size(), sim_s_, wall_s_, RealtimeFactor());
  os << buf;
  for (const auto& [topic, n] : messages_) {
    std::snprintf(buf, sizeof(buf),
                  "  %-36s %8llu messages  %8.2f Hz achieved  %6.2f Hz recorded\n", topic.c_str(),
                  static_cast<unsigned long long>(n), wall_s_ > 0 ? n / wall_s_ : 0.0,
                  sim_s_ > 0 ? n / sim_s_ : 0.0);
    os << buf;
  }
  os << "  skipped: " << skipped_;
  for (const auto& [reason, n] : skipped_by_reason_) os << "  " << reason << "=" << n;
  os << "\n";
  if (lockstep_answers_ + lockstep_timeouts_ > 0)
    os << "  lockstep: " << lockstep_answers_ << " answered, " << lockstep_timeouts_
       << " timed out\n";
  return os.str();
}

bool ReplaySummary::WriteJson(const std::string& path, std::string* error) const {
  std::ofstream out(path);
  if (!out) {
    if (error) *error = path + ": cannot open for writing";
    return false;
  }
  out << ToJson() << "\n";
  if (!out) {
    if (error) *error = path + ": write failed";
    return false;
  }
  return true;
}

}  // namespace mapunc::bridge
