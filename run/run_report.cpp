#include "run/run_report.hpp"

#include <string>

#include "run/format_double.hpp"

namespace mapunc::run {

using nlohmann::json;

namespace {

void PrintRates(const json& s, std::FILE* out) {
  std::fprintf(out, "\n%-34s %9s %9s %8s %6s %6s %8s\n", "topic", "nominal", "achieved", "messages",
               "lost", "late", "dropped");
  for (const auto& [topic, r] : s["rates"].items())
    std::fprintf(
        out, "%-34s %9.2f %9.2f %8lld %6lld %6lld %8lld\n", topic.c_str(),
        r.value("nominal_hz", 0.0), r.value("achieved_hz", 0.0),
        static_cast<long long>(r.value("messages", 0)), static_cast<long long>(r.value("lost", 0)),
        static_cast<long long>(r.value("late", 0)), static_cast<long long>(r.value("dropped", 0)));
}

void PrintLatency(const json& s, std::FILE* out) {
  auto ms = [](const json& d, const char* k) {
    return d.contains(k) && d[k].is_number() ? FormatDouble("%8.1f", d[k].get<double>())
                                             : std::string("       -");
  };
  std::fprintf(out, "\n%-34s %8s %8s %s\n", "latency (ms)", "p50", "p99",
               "  first 100 cycles: p99");
  for (const char* k : {"end_to_end", "mapper", "predictor"}) {
    const json& d = s["latency_ms"][k];
    const std::string startup = d.contains("startup_p99") ? "  " + ms(d, "startup_p99") : "";
    std::fprintf(out, "%-34s %s %s%s\n", k, ms(d, "p50").c_str(), ms(d, "p99").c_str(),
                 startup.c_str());
  }
}

void PrintMapScores(const json& s, std::FILE* out) {
  const json m = s.value("map", json());
  if (m.is_object() && m.contains("mAP")) {
    std::fprintf(out, "\nmap: mAP %.3f", m.value("mAP", 0.0));
    if (m.contains("calibration"))
      std::fprintf(out, "  coverage_50 %.3f  coverage_90 %.3f  NLL %.3f",
                   m["calibration"].value("coverage_50", 0.0),
                   m["calibration"].value("coverage_90", 0.0), m["calibration"].value("nll", 0.0));
    std::fprintf(out, "\n");
  } else {
    const std::string why = s.contains("map_error") ? s["map_error"].get<std::string>() : "";
    std::fprintf(out, "\nmap: not scored%s\n", why.empty() ? "" : (": " + why).c_str());
  }
}

void PrintPredictionScores(const json& s, std::FILE* out) {
  const json p = s.value("prediction", json::object());
  std::fprintf(out, "\n%-34s %8s %8s %8s %7s\n", "prediction", "minADE", "minFDE", "MR", "count");
  for (const char* k :
       {"with_map_uncertainty", "offline_with_map_uncertainty", "without_map_uncertainty"}) {
    if (!p.contains(k) || !p[k].is_object() || !p[k].contains("minADE")) {
      std::fprintf(out, "%-34s %8s\n", k, "-");
      continue;
    }
    const json& r = p[k];
    std::fprintf(out, "%-34s %8.3f %8.3f %8.3f %7lld\n", k, r.value("minADE", 0.0),
                 r.value("minFDE", 0.0), r.value("MR", 0.0),
                 static_cast<long long>(r.value("count", 0)));
  }
  if (p.contains("change_pct"))
    std::fprintf(out, "%-34s %7.1f%% %7.1f%% %7.1f%%\n", "with vs without (offline)",
                 p["change_pct"].value("minADE", 0.0), p["change_pct"].value("minFDE", 0.0),
                 p["change_pct"].value("MR", 0.0));
  if (p.contains("note")) std::fprintf(out, "(%s)\n", p["note"].get<std::string>().c_str());
  if (s.contains("prediction_error"))
    std::fprintf(out, "not scored: %s\n", s["prediction_error"].get<std::string>().c_str());
}

}  // namespace

void PrintRunReport(const json& s, std::FILE* out) {
  PrintRates(s, out);
  PrintLatency(s, out);
  PrintMapScores(s, out);
  PrintPredictionScores(s, out);
}

}  // namespace mapunc::run
