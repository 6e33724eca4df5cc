#include "run/run_stats.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace mapunc::run {

double Quantile(std::vector<double> values, double p) {
  if (values.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(values.begin(), values.end());
  const double pos = std::clamp(p, 0.0, 1.0) * static_cast<double>(values.size() - 1);
  const size_t lo = static_cast<size_t>(std::floor(pos));
  const size_t hi = std::min(lo + 1, values.size() - 1);
  return values[lo] + (pos - static_cast<double>(lo)) * (values[hi] - values[lo]);
}

Distribution Summarize(const std::vector<double>& values) {
  Distribution d;
  d.count = static_cast<int64_t>(values.size());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (values.empty()) {
    d.p50 = d.p99 = d.mean = d.max = nan;
    return d;
  }
  d.p50 = Quantile(values, 0.50);
  d.p99 = Quantile(values, 0.99);
  double sum = 0.0;
  for (double v : values) sum += v;
  d.mean = sum / static_cast<double>(values.size());
  d.max = *std::max_element(values.begin(), values.end());
  return d;
}

RateStats ComputeRate(std::vector<Arrival> arrivals, double nominal_hz) {
  RateStats r;
  r.nominal_hz = nominal_hz;
  r.messages = static_cast<int64_t>(arrivals.size());
  std::map<std::string, std::vector<Arrival>> by_producer;
  for (auto& a : arrivals) by_producer[a.producer].push_back(a);
  r.producers = static_cast<int64_t>(by_producer.size());
  double rate_sum = 0.0;
  int rated = 0;
  for (auto& [producer, list] : by_producer) {
    std::sort(list.begin(), list.end(),
              [](const Arrival& a, const Arrival& b) { return a.receive_ns < b.receive_ns; });
    // Lost: gaps in the sequence numbers between the first and the last seen.
    std::vector<uint32_t> seqs;
    for (const auto& a : list) seqs.push_back(a.seq);
    std::sort(seqs.begin(), seqs.end());
    seqs.erase(std::unique(seqs.begin(), seqs.end()), seqs.end());
    if (!seqs.empty() && seqs.front() > 0)
      r.lost +=
          static_cast<int64_t>(seqs.back() - seqs.front() + 1) - static_cast<int64_t>(seqs.size());
    if (nominal_hz > 0.0) {
      const double late_gap_ns = 1.5e9 / nominal_hz;
      for (size_t i = 1; i < list.size(); ++i)
        if (static_cast<double>(list[i].receive_ns - list[i - 1].receive_ns) > late_gap_ns)
          ++r.late;
    }
    if (list.size() >= 2) {
      const double span_s = (list.back().receive_ns - list.front().receive_ns) / 1e9;
      r.duration_s = std::max(r.duration_s, span_s);
      if (span_s > 0.0) {
        rate_sum += static_cast<double>(list.size() - 1) / span_s;
        ++rated;
      }
    }
  }
  r.achieved_hz = rated > 0 ? rate_sum / rated : 0.0;
  return r;
}

LatencyResult EndToEndLatency(const LatencyInputs& in) {
  LatencyResult out;
  for (const auto& p : in.predictions) {
    if (p.map_stamp_ns == 0) {
      ++out.without_map;
      continue;
    }
    auto m = in.map_inputs.find(p.map_stamp_ns);
    if (m == in.map_inputs.end() || m->second.empty()) {
      ++out.untraced;
      continue;
    }
    int64_t oldest_publish = std::numeric_limits<int64_t>::max();
    int64_t newest_publish = std::numeric_limits<int64_t>::min();
    for (int64_t cam_stamp : m->second) {
      auto c = in.camera_publish_ns.find(cam_stamp);
      if (c == in.camera_publish_ns.end()) continue;
      oldest_publish = std::min(oldest_publish, c->second);
      newest_publish = std::max(newest_publish, c->second);
    }
    if (oldest_publish == std::numeric_limits<int64_t>::max()) {
      ++out.untraced;
      continue;
    }
    out.end_to_end_ms.push_back((p.receive_ns - oldest_publish) / 1e6);
    out.camera_spread_ms.push_back((newest_publish - oldest_publish) / 1e6);
    if (auto mp = in.map_publish_ns.find(p.map_stamp_ns); mp != in.map_publish_ns.end()) {
      out.camera_to_map_ms.push_back((mp->second - oldest_publish) / 1e6);
      out.map_to_prediction_ms.push_back((p.receive_ns - mp->second) / 1e6);
    }
  }
  return out;
}

HealthLatencySummary SummarizeHealthLatency(const std::vector<HealthLatencyReport>& reports,
                                            uint64_t min_cycles_for_p99) {
  HealthLatencySummary out;
  out.messages = reports.size();
  std::vector<double> p50, p99_steady, p99_startup;
  for (const HealthLatencyReport& r : reports) {
    p50.push_back(r.p50_ms);
    if (r.cycles >= min_cycles_for_p99)
      p99_steady.push_back(r.p99_ms);
    else
      p99_startup.push_back(r.p99_ms);
  }
  out.p50_ms = Quantile(p50, 0.5);
  out.startup_p99_ms = p99_startup.empty()
                           ? std::numeric_limits<double>::quiet_NaN()
                           : *std::max_element(p99_startup.begin(), p99_startup.end());
  out.p99_from_startup_only = p99_steady.empty() && !p99_startup.empty();
  out.p99_ms = Quantile(out.p99_from_startup_only ? p99_startup : p99_steady, 0.99);
  return out;
}

}  // namespace mapunc::run
