#include "viz/time_chart.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/imgproc.hpp>

namespace mapunc::viz {
namespace {

constexpr int kLeft = 70, kRight = 230, kTop = 34, kBottom = 40;  // legend on the right

std::string Tick(double v) {
  char b[32];
  std::snprintf(b, sizeof(b), std::fabs(v) >= 100 || v == std::floor(v) ? "%.0f" : "%.2g", v);
  return b;
}

// A round step giving about `n` ticks over `range`.
double NiceStep(double range, int n) {
  const double raw = range / n, mag = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (raw <= m * mag) return m * mag;
  return 10 * mag;
}

}  // namespace

cv::Scalar SeriesColour(size_t i) {
  static const int kBgr[][3] = {{180, 119, 31},  {14, 127, 255}, {44, 160, 44},   {40, 39, 214},
                                {189, 103, 148}, {75, 86, 140},  {194, 119, 227}, {127, 127, 127},
                                {34, 189, 188},  {207, 190, 23}, {0, 0, 0},       {120, 200, 120}};
  const int* c = kBgr[i % (sizeof(kBgr) / sizeof(kBgr[0]))];
  return cv::Scalar(c[0], c[1], c[2]);
}

cv::Mat DrawTimeChart(const TimeChart& c) {
  cv::Mat img(c.height_px, c.width_px, CV_8UC3, cv::Scalar(255, 255, 255));
  double t_max = 1, y_min = 0, y_max = 0;
  for (const auto& s : c.series)
    for (size_t i = 0; i < s.t_s.size() && i < s.value.size(); ++i) {
      if (!std::isfinite(s.value[i])) continue;
      t_max = std::max(t_max, s.t_s[i]);
      y_min = std::min(y_min, s.value[i]);
      y_max = std::max(y_max, s.value[i]);
    }
  for (const auto& sp : c.spans) t_max = std::max(t_max, sp.to_s);
  if (y_max <= y_min) y_max = y_min + 1;
  y_max += 0.05 * (y_max - y_min);
  const int w = c.width_px - kLeft - kRight, h = c.height_px - kTop - kBottom;
  auto px = [&](double t, double v) {
    return cv::Point(kLeft + static_cast<int>(std::lround(t / t_max * w)),
                     kTop + h - static_cast<int>(std::lround((v - y_min) / (y_max - y_min) * h)));
  };
  for (const auto& sp : c.spans) {  // faults: shaded behind the lines
    const int x0 = px(sp.from_s, y_max).x, x1 = std::max(px(sp.to_s, y_max).x, x0 + 2);
    cv::rectangle(img, cv::Point(x0, kTop), cv::Point(x1, kTop + h), cv::Scalar(215, 215, 245),
                  cv::FILLED);
    cv::putText(img, sp.label, cv::Point(x0 + 2, kTop + 12), cv::FONT_HERSHEY_SIMPLEX, 0.35,
                cv::Scalar(60, 60, 160), 1, cv::LINE_AA);
  }
  const double ys = NiceStep(y_max - y_min, 5), ts = NiceStep(t_max, 8);
  for (double v = std::ceil(y_min / ys) * ys; v <= y_max; v += ys) {
    cv::line(img, px(0, v), px(t_max, v), cv::Scalar(230, 230, 230), 1);
    cv::putText(img, Tick(v), cv::Point(8, px(0, v).y + 4), cv::FONT_HERSHEY_SIMPLEX, 0.4,
                cv::Scalar(60, 60, 60), 1, cv::LINE_AA);
  }
  for (double t = 0; t <= t_max; t += ts)
    cv::putText(img, Tick(t), cv::Point(px(t, y_min).x - 8, kTop + h + 16),
                cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(60, 60, 60), 1, cv::LINE_AA);
  const cv::Scalar ink(30, 30, 30);
  cv::rectangle(img, cv::Point(kLeft, kTop), cv::Point(kLeft + w, kTop + h), cv::Scalar(90, 90, 90),
                1);
  cv::putText(img, c.title, cv::Point(kLeft, 16), cv::FONT_HERSHEY_SIMPLEX, 0.55, ink, 1,
              cv::LINE_AA);
  cv::putText(img, "time since the soak began (s)", cv::Point(kLeft + w / 2 - 100, c.height_px - 8),
              cv::FONT_HERSHEY_SIMPLEX, 0.45, ink, 1, cv::LINE_AA);
  cv::putText(img, c.y_label, cv::Point(8, kTop - 4), cv::FONT_HERSHEY_SIMPLEX, 0.4, ink, 1,
              cv::LINE_AA);
  for (size_t k = 0; k < c.series.size(); ++k) {
    const TimeSeries& s = c.series[k];
    const cv::Scalar colour = SeriesColour(k);
    for (size_t i = 1; i < s.t_s.size() && i < s.value.size(); ++i)
      if (std::isfinite(s.value[i - 1]) && std::isfinite(s.value[i]))
        cv::line(img, px(s.t_s[i - 1], s.value[i - 1]), px(s.t_s[i], s.value[i]), colour, 1,
                 cv::LINE_AA);
    const int ly = kTop + 12 + static_cast<int>(k) * 16;
    cv::line(img, cv::Point(kLeft + w + 10, ly - 4), cv::Point(kLeft + w + 30, ly - 4), colour, 2);
    cv::putText(img, s.name, cv::Point(kLeft + w + 34, ly), cv::FONT_HERSHEY_SIMPLEX, 0.38, ink, 1,
                cv::LINE_AA);
  }
  return img;
}

}  // namespace mapunc::viz
