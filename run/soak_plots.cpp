#include "run/soak_plots.hpp"

#include <cmath>
#include <opencv2/imgcodecs.hpp>
#include <stdexcept>

#include "run/run_stats.hpp"
#include "viz/time_chart.hpp"

namespace mapunc::run {
namespace {

constexpr double kRateBinS = 5.0;

std::vector<viz::TimeSpan> FaultSpans(const SoakRecord& r) {
  std::vector<viz::TimeSpan> spans;
  for (const auto& f : r.faults)
    if (f.at_s) spans.push_back({*f.at_s, f.ends_s ? *f.ends_s : r.duration_s, f.kind});
  return spans;
}

// "mapunc/camera/CAM_FRONT/image" -> "CAM_FRONT", "mapunc/map" -> "map".
std::string ShortTopic(const std::string& t) {
  const std::string cam = "mapunc/camera/";
  if (t.rfind(cam, 0) == 0) return t.substr(cam.size(), t.rfind('/') - cam.size());
  return t.substr(t.find('/') + 1);
}

void Write(const std::string& path, const viz::TimeChart& chart, std::vector<std::string>* out) {
  if (!cv::imwrite(path, viz::DrawTimeChart(chart)))
    throw std::runtime_error("cannot write " + path);
  out->push_back(path);
}

}  // namespace

std::vector<std::string> DrawSoakPlots(const SoakRecord& r, const std::string& out_dir) {
  std::vector<std::string> written;
  viz::TimeChart rss{"resident memory per service", "RSS (MB)", {}, FaultSpans(r)};
  for (const auto& [svc, samples] : r.processes) {
    viz::TimeSeries s{svc, {}, {}};
    int incarnation = 0;
    for (const auto& x : samples) {
      if (x.incarnation != incarnation) s.t_s.push_back(x.t_s), s.value.push_back(NAN);
      incarnation = x.incarnation;
      s.t_s.push_back(x.t_s), s.value.push_back(x.rss_mb);
    }
    rss.series.push_back(std::move(s));
  }
  Write(out_dir + "/rss.png", rss, &written);

  viz::TimeChart lat{
      "end-to-end latency, tracks written -> predictions received", "ms", {}, FaultSpans(r)};
  viz::TimeSeries p50{"p50 per second", {}, {}}, mx{"max per second", {}, {}};
  for (size_t i = 0; i < r.latency.size();) {  // per second: the line stays readable for hours
    const double sec = std::floor(r.latency[i].t_s);
    std::vector<double> v;
    for (; i < r.latency.size() && std::floor(r.latency[i].t_s) == sec; ++i)
      v.push_back(r.latency[i].ms);
    const Distribution d = Summarize(v);
    p50.t_s.push_back(sec + 0.5), p50.value.push_back(d.p50);
    mx.t_s.push_back(sec + 0.5), mx.value.push_back(d.max);
  }
  lat.series = {p50, mx};
  Write(out_dir + "/latency.png", lat, &written);

  viz::TimeChart rates{"rate per topic (5 s bins)", "Hz", {}, FaultSpans(r)};
  rates.height_px = 520;
  const int bins = static_cast<int>(std::ceil(r.duration_s / kRateBinS));
  for (const auto& [topic, series] : r.topics) {
    std::vector<double> count(static_cast<size_t>(std::max(bins, 0)), 0.0);
    for (const auto& e : series.events) {
      const int b = static_cast<int>(e.t_s / kRateBinS);
      if (b >= 0 && b < bins) count[b] += 1;
    }
    viz::TimeSeries s{ShortTopic(topic), {}, {}};
    for (int b = 0; b < bins; ++b) {
      const double len = std::min(kRateBinS, r.duration_s - b * kRateBinS);
      if (len < 1.0) break;  // a sliver at the end would make a spike
      s.t_s.push_back(b * kRateBinS + len / 2), s.value.push_back(count[b] / len);
    }
    rates.series.push_back(std::move(s));
  }
  Write(out_dir + "/rates.png", rates, &written);
  return written;
}

}  // namespace mapunc::run
