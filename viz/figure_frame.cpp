#include "viz/figure_frame.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "common/map_types.hpp"
#include "viz/map_drawing.hpp"

namespace mapunc::viz {
namespace {

constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;
constexpr double kTextScale = 0.42;
const cv::Scalar kText{40, 40, 40};
constexpr int kLineHeight = 18;
constexpr int kLeftMargin = 58;    // x tick labels and the axis name
constexpr int kBottomMargin = 40;  // y tick labels and the axis name
constexpr int kLegendWidth = 180;

void Text(cv::Mat& im, const std::string& s, cv::Point at, double scale = kTextScale) {
  cv::putText(im, s, at, kFont, scale, kText, 1, cv::LINE_AA);
}

int TextWidth(const std::string& s, double scale = kTextScale) {
  int baseline = 0;
  return cv::getTextSize(s, kFont, scale, 1, &baseline).width;
}

std::string Metres(double v) {
  char buf[16];
  std::snprintf(buf, sizeof(buf), "%g", v);
  return buf;
}

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream ss(text);
  for (std::string line; std::getline(ss, line);) out.push_back(line);
  return out;
}

void DrawMark(cv::Mat& im, const LegendEntry& e, cv::Point at) {
  const cv::Point a = at, b = at + cv::Point(22, 0);
  switch (e.mark) {
    case LegendEntry::Mark::kLine:
      cv::line(im, a, b, e.colour, 2, cv::LINE_AA);
      break;
    case LegendEntry::Mark::kDashed:
      for (int u = 0; u < 22; u += 8)
        cv::line(im, a + cv::Point(u, 0), a + cv::Point(u + 4, 0), e.colour, 2, cv::LINE_AA);
      break;
    case LegendEntry::Mark::kBox:
      cv::rectangle(im, a + cv::Point(4, -5), a + cv::Point(18, 5), e.colour, 2, cv::LINE_AA);
      break;
    case LegendEntry::Mark::kEllipse:
      cv::ellipse(im, a + cv::Point(11, 0), {10, 5}, 0, 0, 360, e.colour, cv::FILLED, cv::LINE_AA);
      break;
    case LegendEntry::Mark::kCross:
      cv::drawMarker(im, a + cv::Point(11, 0), e.colour, cv::MARKER_CROSS, 9, 2, cv::LINE_AA);
      break;
  }
}

}  // namespace

std::vector<LegendEntry> MapClassLegend() {
  std::vector<LegendEntry> out;
  for (int c = 0; c < kNumMapClasses; ++c)
    out.push_back({kMapClassNames[c], ClassColour(static_cast<MapClass>(c))});
  return out;
}

void DrawScaleBar(BevCanvas& canvas, double length_m) {
  cv::Mat& im = canvas.image();
  const int len = static_cast<int>(std::lround(length_m * canvas.PxPerM()));
  const int right = im.cols - 10, y = im.rows - 12;
  if (len <= 0 || len > im.cols - 20) return;
  cv::rectangle(im, {right - len, y - 3}, {right, y}, kText, cv::FILLED);
  const std::string label = Metres(length_m) + " m";
  Text(im, label, {right - len / 2 - TextWidth(label) / 2, y - 7});
}

cv::Mat FramePanel(const BevCanvas& canvas, const std::string& title,
                   const std::vector<LegendEntry>& legend, double tick_m) {
  const cv::Mat& map = canvas.image();
  const std::vector<std::string> title_lines = Lines(title);
  const int top = 8 + kLineHeight * static_cast<int>(std::max<size_t>(1, title_lines.size()));
  const int legend_w = legend.empty() ? 10 : kLegendWidth;
  cv::Mat out(top + map.rows + kBottomMargin, kLeftMargin + map.cols + legend_w, CV_8UC3,
              cv::Scalar(255, 255, 255));
  map.copyTo(out(cv::Rect(kLeftMargin, top, map.cols, map.rows)));
  cv::rectangle(out, {kLeftMargin - 1, top - 1}, {kLeftMargin + map.cols, top + map.rows},
                {150, 150, 150}, 1);
  for (size_t i = 0; i < title_lines.size(); ++i)
    Text(out, title_lines[i], {kLeftMargin, 4 + kLineHeight * static_cast<int>(i + 1) - 4},
         i == 0 ? 0.5 : kTextScale);

  // Ticks through the ego origin, as the grid: x forward along the left edge, y left along the
  // bottom edge (y grows to the left of the image, as seen from above).
  const double hx = 0.5 * canvas.view().range_x_m, hy = 0.5 * canvas.view().range_y_m;
  if (tick_m > 0.0) {
    for (double x = -std::floor(hx / tick_m) * tick_m; x <= hx + 1e-9; x += tick_m) {
      const int v = top + static_cast<int>(std::lround(canvas.ToPixel({x, 0.0}).y));
      cv::line(out, {kLeftMargin - 5, v}, {kLeftMargin - 1, v}, kText, 1);
      const std::string s = Metres(x);
      Text(out, s, {kLeftMargin - 8 - TextWidth(s), v + 4});
    }
    for (double y = -std::floor(hy / tick_m) * tick_m; y <= hy + 1e-9; y += tick_m) {
      const int u = kLeftMargin + static_cast<int>(std::lround(canvas.ToPixel({0.0, y}).x));
      cv::line(out, {u, top + map.rows}, {u, top + map.rows + 4}, kText, 1);
      const std::string s = Metres(y);
      Text(out, s, {u - TextWidth(s) / 2, top + map.rows + 17});
    }
  }
  const std::string y_name = "y left (m)";
  Text(out, y_name, {kLeftMargin + map.cols / 2 - TextWidth(y_name) / 2, top + map.rows + 34});
  // The x axis name, written upwards along the left margin.
  const std::string x_name = "x forward (m)";
  cv::Mat label(kLineHeight, TextWidth(x_name) + 4, CV_8UC3, cv::Scalar(255, 255, 255));
  Text(label, x_name, {2, kLineHeight - 5});
  cv::rotate(label, label, cv::ROTATE_90_COUNTERCLOCKWISE);
  const int lv = top + map.rows / 2 - label.rows / 2;
  if (lv >= 0 && lv + label.rows <= out.rows)
    label.copyTo(out(cv::Rect(2, lv, label.cols, label.rows)));

  int y = top + 14;
  for (const auto& e : legend) {
    const cv::Point at(kLeftMargin + map.cols + 10, y);
    DrawMark(out, e, at + cv::Point(0, -4));
    Text(out, e.label, at + cv::Point(28, 0));
    y += kLineHeight;
  }
  return out;
}

}  // namespace mapunc::viz
