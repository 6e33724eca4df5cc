#include "run/soak_report.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "run/run_stats.hpp"
#include "run/soak_stats.hpp"

namespace mapunc::run {
namespace {

using nlohmann::json;

// Three decimals, null for NaN (JSON has no NaN).
json Num(double v) {
  if (!std::isfinite(v)) return nullptr;
  return std::round(v * 1000.0) / 1000.0;
}
json Num(const std::optional<double>& v) { return v ? Num(*v) : json(nullptr); }

const std::vector<std::string> kServices = {"bridge", "mapper", "predictor"};

// Samples lost on a topic, inside or outside the fault windows.
uint64_t Lost(const TopicSeries& s, const std::vector<Window>& faults, bool inside) {
  uint64_t n = 0;
  for (const auto& e : s.events)
    if (e.lost > 0 && InAny(faults, e.t_s) == inside) n += e.lost;
  return n;
}

size_t CountIn(const TopicSeries& s, const Window& w) {
  return std::count_if(s.events.begin(), s.events.end(),
                       [&w](const TopicEvent& e) { return w.Contains(e.t_s); });
}

// Every minute; the last one however long it was, unless it is a sliver
// (under 1 s: its rates would be noise).
std::vector<Window> CsvRows(double duration_s) {
  std::vector<Window> rows;
  for (double t = 0; t < duration_s; t += 60.0)
    if (t == 0 || duration_s - t >= 1.0) rows.push_back({t, std::min(t + 60.0, duration_s)});
  return rows;
}

}  // namespace

std::vector<std::string> Dependants(const FaultRecord& f) {
  const std::string m = "mapunc-mapper", p = "mapunc-predictor";
  if (f.kind == "drop_camera") return {m};
  if (f.kind == "corrupt")
    return f.target == "images"   ? std::vector<std::string>{m}
           : f.target == "tracks" ? std::vector<std::string>{p}
                                  : std::vector<std::string>{m, p};
  if (f.target == "mapper") return {p};
  if (f.target == "predictor") return {};  // no service reads predictions
  return {m, p};                           // the bridge: everything downstream
}

std::optional<double> DetectedAt(const SoakRecord& r, const FaultRecord& f) {
  if (!f.at_s) return std::nullopt;
  const double until = (f.ends_s ? *f.ends_s : r.duration_s) + kRecoveryAllowanceS;
  const std::vector<std::string> dependants = Dependants(f);
  for (const auto& h : r.health)
    if (h.level != HealthLevel::kOk && h.t_s >= *f.at_s && h.t_s <= until &&
        std::find(dependants.begin(), dependants.end(), h.service) != dependants.end())
      return h.t_s;
  return std::nullopt;
}

std::optional<double> RecoveredAt(const SoakRecord& r, const FaultRecord& f) {
  if (!f.ends_s) return std::nullopt;
  for (const auto& p : r.predictions)
    if (p.map_used && p.t_s >= *f.ends_s) return p.t_s;
  return std::nullopt;
}

std::string DescribeFaults(const SoakRecord& r) {
  std::ostringstream os;
  os.setf(std::ios::fixed);
  os.precision(2);
  const auto it = r.topics.find("mapunc/map");
  for (const auto& f : r.faults) {
    os << f.kind << " " << f.target << ":";
    if (!f.at_s || !f.ends_s) {
      os << " not carried out to its end\n";
      continue;
    }
    os << " at " << *f.at_s << " s, ends " << *f.ends_s << " s";
    if (const auto d = DetectedAt(r, f)) os << ", detected +" << *d - *f.at_s << " s";
    if (it != r.topics.end())
      for (const auto& e : it->second.events)
        if (e.t_s >= *f.ends_s) {
          os << ", first map +" << e.t_s - *f.ends_s << " s";
          break;
        }
    if (const auto rec = RecoveredAt(r, f))
      os << ", first map-based prediction +" << *rec - *f.ends_s << " s";
    os << "\n";
  }
  return os.str();
}

json BuildSoakJson(const SoakRecord& r) {
  json j;
  j["duration_s"] = Num(r.duration_s);
  j["crashes"] = r.crashes;
  j["restarts"] = json::object();
  for (const auto& s : kServices) j["restarts"][s] = r.restarts.count(s) ? r.restarts.at(s) : 0;

  const std::vector<Window> faults = FaultWindows(r.faults, r.duration_s);
  j["lost"] = json::object();
  j["lost_in_faults"] = json::object();
  bool lost_outside = false;
  for (const auto& [topic, s] : r.topics) {
    if (!s.reliable) continue;
    const uint64_t out = Lost(s, faults, false);
    j["lost"][topic] = out;
    j["lost_in_faults"][topic] = Lost(s, faults, true);
    lost_outside |= out > 0;
  }

  j["rate_hz"] = json::object();
  for (const auto& [topic, s] : r.topics) {
    std::vector<double> rates;
    for (const Window& w : MinuteWindows(r.duration_s))
      rates.push_back(static_cast<double>(CountIn(s, w)) / (w.to_s - w.from_s));
    j["rate_hz"][topic] = {
        {"min", rates.empty() ? json(nullptr) : Num(*std::min_element(rates.begin(), rates.end()))},
        {"p50", Num(Quantile(rates, 0.5))}};
  }

  std::vector<double> lat;
  for (const auto& l : r.latency) lat.push_back(l.ms);
  const Distribution d = Summarize(lat);
  j["latency_ms"]["end_to_end"] = {{"p50", Num(d.p50)}, {"p99", Num(d.p99)}, {"max", Num(d.max)}};

  j["rss_mb"] = json::object();
  j["rss_growth_mb_per_h"] = json::object();
  j["cpu_pct"] = json::object();
  for (const auto& s : kServices) {
    const auto it = r.processes.find(s);
    if (it == r.processes.end() || it->second.empty()) {
      j["rss_mb"][s] = {{"start", nullptr}, {"end", nullptr}, {"max", nullptr}};
      j["rss_growth_mb_per_h"][s] = nullptr;
      j["cpu_pct"][s] = {{"p50", nullptr}};
      continue;
    }
    const auto& p = it->second;
    std::vector<double> cpu;
    double max_rss = 0;
    for (const auto& x : p) cpu.push_back(x.cpu_pct), max_rss = std::max(max_rss, x.rss_mb);
    j["rss_mb"][s] = {
        {"start", Num(p.front().rss_mb)}, {"end", Num(p.back().rss_mb)}, {"max", Num(max_rss)}};
    j["rss_growth_mb_per_h"][s] = Num(GrowthMbPerHour(p, 60.0));
    j["cpu_pct"][s] = {{"p50", Num(Quantile(cpu, 0.5))}};
  }

  j["faults"] = json::array();
  bool all_recovered = true;
  for (const auto& f : r.faults) {
    const auto detected = DetectedAt(r, f);
    const auto recovered = RecoveredAt(r, f);
    all_recovered &= recovered && f.ends_s && *recovered - *f.ends_s <= kRecoveryLimitS;
    j["faults"].push_back({{"kind", f.kind},
                           {"target", f.target},
                           {"at_s", Num(f.at_s)},
                           {"ends_s", Num(f.ends_s)},
                           {"detected_s", Num(detected)},
                           {"recovered_s", Num(recovered)}});
  }
  // Also nothing the services published may break the contract (no key of its
  // own: the issue fixes the keys; the soak prints the counts).
  uint64_t violations = 0;
  for (const auto& [topic, n] : r.violations) violations += n;
  j["ok"] = r.crashes == 0 && !lost_outside && all_recovered && violations == 0;
  return j;
}

std::string BuildSoakCsv(const SoakRecord& r) {
  std::ostringstream os;
  os << "minute,start_s,end_s,faults";
  for (const auto& [topic, s] : r.topics) os << ",rate_hz." << topic;
  for (const auto& [topic, s] : r.topics)
    if (s.reliable) os << ",lost." << topic;
  for (const auto& [topic, s] : r.topics) os << ",late." << topic;
  os << ",latency_ms.p50,latency_ms.p99,latency_ms.max";
  for (const auto& s : kServices)
    os << ",rss_mb." << s << ",cpu_pct." << s << ",threads." << s << ",open_files." << s;
  os << "\n";
  auto cell = [&os](double v) {
    os << ",";
    if (std::isfinite(v)) os << std::round(v * 1000.0) / 1000.0;
  };
  const std::vector<Window> rows = CsvRows(r.duration_s);
  for (size_t m = 0; m < rows.size(); ++m) {
    const Window& w = rows[m];
    os << m << "," << w.from_s << "," << w.to_s << ",";
    std::string active;
    for (const auto& f : r.faults)
      if (f.at_s && *f.at_s < w.to_s && (f.ends_s ? *f.ends_s : r.duration_s) >= w.from_s)
        active += (active.empty() ? "" : ";") + f.kind + ":" + f.target;
    os << '"' << active << '"';  // quoted: a target may hold a comma
    for (const auto& [topic, s] : r.topics) cell(CountIn(s, w) / (w.to_s - w.from_s));
    for (const auto& [topic, s] : r.topics) {
      if (!s.reliable) continue;
      uint64_t lost = 0;
      for (const auto& e : s.events)
        if (w.Contains(e.t_s)) lost += e.lost;
      cell(static_cast<double>(lost));
    }
    for (const auto& [topic, s] : r.topics)
      cell(static_cast<double>(
          std::count_if(s.events.begin(), s.events.end(),
                        [&w](const TopicEvent& e) { return e.late && w.Contains(e.t_s); })));
    std::vector<double> lat;
    for (const auto& l : r.latency)
      if (w.Contains(l.t_s)) lat.push_back(l.ms);
    const Distribution d = Summarize(lat);
    cell(d.p50), cell(d.p99), cell(d.max);
    for (const auto& s : kServices) {
      double rss = NAN, cpu = 0, n = 0;
      int threads = 0, files = 0;
      if (r.processes.count(s))
        for (const auto& x : r.processes.at(s))
          if (w.Contains(x.t_s)) {
            rss = x.rss_mb;  // the last sample of the minute
            cpu += x.cpu_pct, n += 1;
            threads = std::max(threads, x.threads), files = std::max(files, x.open_files);
          }
      cell(rss), cell(n > 0 ? cpu / n : NAN), cell(n > 0 ? threads : NAN),
          cell(n > 0 ? files : NAN);
    }
    os << "\n";
  }
  return os.str();
}

}  // namespace mapunc::run
