#include "run/run_html_report.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "run/format_double.hpp"

namespace mapunc::run {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::string Escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string Cell(const json& v) {
  if (v.is_number_float()) return FormatDouble("%.3f", v.get<double>());
  if (v.is_number()) return std::to_string(v.get<long long>());
  if (v.is_string()) return Escape(v.get<std::string>());
  if (v.is_boolean()) return v.get<bool>() ? "yes" : "no";
  if (v.is_null()) return "&ndash;";
  return Escape(v.dump());
}

// A path of the summary (absolute or relative to the working directory) as the page sees it.
std::string Relative(const std::string& path, const std::string& run_dir) {
  std::error_code ec;
  const fs::path rel = fs::relative(fs::absolute(path), fs::absolute(run_dir), ec);
  return ec || rel.empty() ? path : rel.generic_string();
}

void Table(std::ostream& o, const std::vector<std::string>& head,
           const std::vector<std::vector<std::string>>& rows) {
  o << "<table><tr>";
  for (const auto& h : head) o << "<th>" << Escape(h) << "</th>";
  o << "</tr>\n";
  for (const auto& r : rows) {
    o << "<tr>";
    for (const auto& c : r) o << "<td>" << c << "</td>";
    o << "</tr>\n";
  }
  o << "</table>\n";
}

void Rates(std::ostream& o, const json& s) {
  if (!s.contains("rates") || !s["rates"].is_object()) return;
  std::vector<std::vector<std::string>> rows;
  for (const auto& [topic, r] : s["rates"].items())
    rows.push_back({Escape(topic), Cell(r.value("nominal_hz", json())),
                    Cell(r.value("achieved_hz", json())), Cell(r.value("messages", json())),
                    Cell(r.value("lost", json())), Cell(r.value("late", json())),
                    Cell(r.value("dropped", json()))});
  o << "<h2>Topics</h2>\n";
  Table(o, {"topic", "nominal Hz", "achieved Hz", "messages", "lost", "late", "dropped"}, rows);
}

void Latency(std::ostream& o, const json& s) {
  if (!s.contains("latency_ms") || !s["latency_ms"].is_object()) return;
  std::vector<std::vector<std::string>> rows;
  for (const auto& [stage, d] : s["latency_ms"].items())
    if (d.is_object())
      rows.push_back({Escape(stage), Cell(d.value("p50", json())), Cell(d.value("p99", json())),
                      Cell(d.value("max", json()))});
  o << "<h2>Latency (ms)</h2>\n";
  Table(o, {"stage", "p50", "p99", "max"}, rows);
}

// Scalars of a nested object as "a.b.c" rows (the map's scores, whose key set grows).
void Flatten(const json& v, const std::string& prefix, int depth,
             std::vector<std::vector<std::string>>* rows) {
  if (v.is_object() && depth < 3) {
    for (const auto& [k, child] : v.items())
      Flatten(child, prefix.empty() ? k : prefix + "." + k, depth + 1, rows);
  } else if (v.is_primitive()) {
    rows->push_back({Escape(prefix), Cell(v)});
  }
}

void MapScores(std::ostream& o, const json& s) {
  o << "<h2>Map</h2>\n";
  if (!s.contains("map") || !s["map"].is_object()) {
    o << "<p>Not scored" << (s.contains("map_error") ? ": " + Cell(s["map_error"]) : "")
      << ".</p>\n";
    return;
  }
  std::vector<std::vector<std::string>> rows;
  for (const char* k : {"mAP", "ap", "calibration", "score", "matched_elements"})
    if (s["map"].contains(k)) Flatten(s["map"][k], k, 1, &rows);
  Table(o, {"figure", "value"}, rows);
}

void PredictionScores(std::ostream& o, const json& s) {
  o << "<h2>Prediction</h2>\n";
  const json p = s.value("prediction", json::object());
  std::vector<std::vector<std::string>> rows;
  for (const auto& [k, r] : p.items())
    if (r.is_object() && r.contains("minADE"))
      rows.push_back({Escape(k), Cell(r["minADE"]), Cell(r.value("minFDE", json())),
                      Cell(r.value("MR", json())), Cell(r.value("count", json()))});
  if (rows.empty()) {
    o << "<p>Not scored"
      << (s.contains("prediction_error") ? ": " + Cell(s["prediction_error"]) : "") << ".</p>\n";
    return;
  }
  Table(o, {"run", "minADE (m)", "minFDE (m)", "MR", "count"}, rows);
}

void Processes(std::ostream& o, const json& s) {
  if (!s.contains("processes") || !s["processes"].is_object()) return;
  std::vector<std::vector<std::string>> rows;
  for (const auto& [name, p] : s["processes"].items()) {
    std::string state = p.is_object() ? Cell(p.value("status", json())) : Cell(p);
    rows.push_back({Escape(name), state});
  }
  o << "<h2>Processes</h2>\n";
  Table(o, {"process", "how it ended"}, rows);
}

// Captions of the figures DrawRunFigures makes; others are shown with their key.
std::string Caption(const std::string& key) {
  if (key == "map_gt_vs_online")
    return "Ground truth (left) and the online map (right) with filled 1-sigma ellipses of b; "
           "the ground truth thin and grey under it.";
  if (key == "prediction_modes")
    return "The ego's six predicted modes with their probabilities and per-step 1-sigma "
           "ellipses, against the true future (dashed); other agents' modes plain.";
  if (key == "uncertainty_effect")
    return "Where map uncertainty changed a prediction most: with it (left) and without it "
           "(right), same map, same moment.";
  return key;
}

void Figures(std::ostream& o, const json& s, const std::string& run_dir) {
  if (!s.contains("figures") || !s["figures"].is_object()) {
    if (s.contains("figures_error"))
      o << "<p>Figures failed: " << Cell(s["figures_error"]) << "</p>\n";
    return;
  }
  const json& f = s["figures"];
  o << "<h2>Figures</h2>\n";
  for (const auto& [key, path] : f.items()) {
    if (!path.is_string()) continue;
    const std::string p = path.get<std::string>();
    if (p.size() < 4 || p.compare(p.size() - 4, 4, ".png") != 0) continue;
    o << "<figure><img src=\"" << Escape(Relative(p, run_dir)) << "\" alt=\"" << Escape(key)
      << "\"><figcaption>" << Escape(Caption(key)) << "</figcaption></figure>\n";
  }
  if (!f.contains("animation_frames_dir") || !f.contains("animation_frames")) return;
  const std::string dir = Relative(f["animation_frames_dir"].get<std::string>(), run_dir);
  const int n = f["animation_frames"].get<int>();
  o << "<h2>Animation</h2>\n<figure><img id=\"animation\" src=\"" << Escape(dir)
    << "/frame_0000.jpg\" alt=\"animation\"><figcaption>The online map and the predictions, " << n
    << " frames at 10 Hz (<a href=\"" << Escape(Relative(f.value("animation", ""), run_dir))
    << "\">MJPG file</a>). <button id=\"play\">pause</button></figcaption></figure>\n"
    << "<script>\n(function() {\n  const n = " << n << ", dir = \"" << Escape(dir) << "\";\n"
    << "  const img = document.getElementById('animation'), btn = "
       "document.getElementById('play');\n"
    << "  let k = 0, timer = null;\n"
    << "  const name = i => dir + '/frame_' + String(i).padStart(4, '0') + '.jpg';\n"
    << "  const play = () => { timer = setInterval(() => { k = (k + 1) % n; img.src = name(k); }, "
       "100); btn.textContent = 'pause'; };\n"
    << "  btn.onclick = () => { if (timer) { clearInterval(timer); timer = null; btn.textContent = "
       "'play'; } else play(); };\n"
    << "  play();\n})();\n</script>\n";
}

}  // namespace

std::string RenderHtmlReport(const json& s, const std::string& run_dir) {
  std::ostringstream o;
  o << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n<title>mapunc run: "
    << Cell(s.value("drive", json(""))) << "</title>\n<style>\n"
    << "body{font-family:sans-serif;margin:2em;color:#222;max-width:1400px}\n"
    << "table{border-collapse:collapse;margin:0.5em 0 1.5em}td,th{border:1px solid #ccc;"
       "padding:3px 8px;text-align:right}th{background:#f2f2f2}td:first-child{text-align:left}\n"
    << "figure{display:inline-block;margin:0 1em 1.5em 0;vertical-align:top}"
       "figcaption{max-width:760px;font-size:90%;color:#555}\n"
    << "</style></head><body>\n<h1>mapunc run</h1>\n<p>Drive <code>"
    << Cell(s.value("drive", json(""))) << "</code> (" << Cell(s.value("version", json("")))
    << "), DDS domain " << Cell(s.value("domain_id", json())) << ", "
    << Cell(s.value("wall_s", json())) << " s wall"
    << (s.value("interrupted", false) ? ", <b>interrupted</b>" : "") << ". The numbers are "
    << "<a href=\"summary.json\">summary.json</a>'s.</p>\n";
  if (s.contains("failure") && !s["failure"].is_null())
    o << "<p><b>Failure:</b> " << Cell(s["failure"]) << "</p>\n";
  MapScores(o, s);
  PredictionScores(o, s);
  Figures(o, s, run_dir);
  Rates(o, s);
  Latency(o, s);
  Processes(o, s);
  o << "</body></html>\n";
  return o.str();
}

std::string WriteHtmlReport(const json& summary, const std::string& run_dir) {
  const std::string path = run_dir + "/index.html";
  std::ofstream f(path);
  f << RenderHtmlReport(summary, run_dir);
  if (!f) throw std::runtime_error("cannot write '" + path + "'");
  return path;
}

}  // namespace mapunc::run
