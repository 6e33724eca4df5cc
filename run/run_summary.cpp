#include "run/run_summary.hpp"

#include <cmath>

#include "dds/topic_registry.hpp"

namespace mapunc::run {

using nlohmann::json;

namespace {

json RatesJson(const RunOptions& o, const SummaryInputs& in) {
  const double speed = o.lockstep || o.rate == 0.0 ? 0.0 : o.rate;
  json rates = json::object();
  for (const auto& [topic, arrivals] : in.recorded->arrivals) {
    double nominal = dds::FindTopic(topic).nominal_rate_hz;
    if (auto it = in.camera_rates.find(topic); it != in.camera_rates.end()) nominal = it->second;
    const RateStats r = ComputeRate(arrivals, nominal * speed);
    const auto dropped = in.live->dropped.find(topic);
    rates[topic] = {{"nominal_hz", r.nominal_hz},
                    {"achieved_hz", r.achieved_hz},
                    {"messages", r.messages},
                    {"producers", r.producers},
                    {"lost", r.lost},
                    {"late", r.late},
                    {"dropped", dropped == in.live->dropped.end() ? 0 : dropped->second},
                    {"duration_s", r.duration_s}};
  }
  return rates;
}

json EndToEndLatencyJson(const LatencyInputs& latency) {
  const LatencyResult e2e = EndToEndLatency(latency);
  json j = DistributionJson(Summarize(e2e.end_to_end_ms));
  j["predictions_without_map"] = e2e.without_map;
  j["untraced"] = e2e.untraced;
  // Where the time goes: images -> map published (camera spread, set assembly,
  // mapping), map published -> prediction received (waiting for the next
  // tracks, predicting, delivery).
  j["camera_to_map"] = DistributionJson(Summarize(e2e.camera_to_map_ms));
  j["map_to_prediction"] = DistributionJson(Summarize(e2e.map_to_prediction_ms));
  j["camera_spread"] = DistributionJson(Summarize(e2e.camera_spread_ms));
  return j;
}

// Processing time per cycle, from the services' health (each message reports
// its window's p50/p99): the median of the p50s and the 99th percentile of
// the p99s, the start-up windows apart (SummarizeHealthLatency). `svc` is
// matched as part of the reporting service's name.
json ServiceLatencyJson(const RecordedTraffic& rec, const std::string& svc) {
  json d = {{"p50", nullptr}, {"p99", nullptr}, {"health_messages", 0}};
  for (const auto& [name, reports] : rec.health_latency)
    if (name.find(svc) != std::string::npos && !reports.empty()) {
      const HealthLatencySummary h = SummarizeHealthLatency(reports);
      d["p50"] = h.p50_ms;
      d["p99"] = h.p99_ms;
      if (std::isfinite(h.startup_p99_ms)) d["startup_p99"] = h.startup_p99_ms;
      if (h.p99_from_startup_only) d["p99_from_startup_only"] = true;
      d["health_messages"] = h.messages;
      d["service"] = name;
    }
  return d;
}

}  // namespace

json DistributionJson(const Distribution& d) {
  auto num = [](double v) { return std::isfinite(v) ? json(v) : json(nullptr); };
  return {{"p50", num(d.p50)},
          {"p99", num(d.p99)},
          {"mean", num(d.mean)},
          {"max", num(d.max)},
          {"count", d.count}};
}

json BuildRunSummary(const RunOptions& o, const SummaryInputs& in) {
  const SupervisionOutcome& live = *in.live;
  const RecordedTraffic& rec = *in.recorded;
  json s;
  s["drive"] = o.drive;
  s["version"] = o.version;
  s["domain_id"] = o.domain_id;
  s["replay"] = o.lockstep ? json("lockstep") : json(o.rate);
  s["wall_s"] = live.wall_s;
  s["interrupted"] = live.interrupted;
  if (live.failed) s["failure"] = live.failure;
  s["recording"] = in.recording;
  for (const auto& p : live.processes)
    s["processes"][p.name] = {
        {"status", p.status.Describe()}, {"clean", p.Clean()}, {"killed", p.killed}};
  s["rates"] = RatesJson(o, in);
  s["latency_ms"]["end_to_end"] = EndToEndLatencyJson(rec.latency);
  for (const char* svc : {"mapper", "predictor", "bridge"})
    s["latency_ms"][svc] = ServiceLatencyJson(rec, svc);
  for (const auto& [svc, states] : rec.health_states) {
    s["health"][svc]["states"] = states;
    if (auto it = rec.health_last_error.find(svc); it != rec.health_last_error.end())
      s["health"][svc]["last_error"] = it->second;
  }
  s["bridge"] = in.bridge_summary;
  return s;
}

}  // namespace mapunc::run
