#include "viz/map_drawing.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <opencv2/imgproc.hpp>

namespace mapunc::viz {
namespace {

constexpr int kShift = 4;  // fractional bits of cv drawing coordinates

cv::Scalar Lighter(const cv::Scalar& c, double keep) {
  return {255 - keep * (255 - c[0]), 255 - keep * (255 - c[1]), 255 - keep * (255 - c[2])};
}

void Polyline(BevCanvas& canvas, const std::vector<Eigen::Vector2d>& pts, bool closed,
              const cv::Scalar& colour, double width_px) {
  if (pts.empty()) return;
  std::vector<cv::Point> px;
  px.reserve(pts.size());
  for (const auto& p : pts) px.push_back(canvas.ToFixedPixel(p, kShift));
  const int w = std::max(1, static_cast<int>(std::lround(width_px)));
  cv::polylines(canvas.image(), std::vector<std::vector<cv::Point>>{px}, closed, colour, w,
                cv::LINE_AA, kShift);
}

// 1-sigma ellipse of an axis-aligned Laplace in the ego frame: the image's u axis is -y and its
// v axis is -x, so the ellipse's horizontal half-axis is sigma_y and its vertical one sigma_x.
void SigmaEllipse(BevCanvas& canvas, const Eigen::Vector2d& centre, double b_x, double b_y,
                  const cv::Scalar& colour) {
  if (!(b_x > 0.0) || !(b_y > 0.0) || !std::isfinite(b_x) || !std::isfinite(b_y)) return;
  const double f = static_cast<double>(1 << kShift);
  const double sx = std::sqrt(2.0) * b_x * canvas.PxPerM(),
               sy = std::sqrt(2.0) * b_y * canvas.PxPerM();
  const double lim = 1e5;
  cv::ellipse(
      canvas.image(), canvas.ToFixedPixel(centre, kShift),
      cv::Size(static_cast<int>(std::min(sy, lim) * f), static_cast<int>(std::min(sx, lim) * f)),
      0.0, 0.0, 360.0, colour, 1, cv::LINE_AA, kShift);
}

}  // namespace

cv::Scalar ClassColour(MapClass cls) {
  switch (cls) {
    case MapClass::kDivider:
      return {0, 170, 235};  // amber-yellow
    case MapClass::kPedCrossing:
      return {220, 90, 20};  // blue
    case MapClass::kBoundary:
      return {40, 160, 40};  // green
    case MapClass::kCenterline:
      return {140, 140, 140};  // grey
  }
  return {0, 0, 0};
}

void DrawMap(BevCanvas& canvas, const std::vector<MapElement>& elements, const MapStyle& style) {
  // Least confident first, so the surest elements end up on top.
  std::vector<size_t> order(elements.size());
  std::iota(order.begin(), order.end(), 0);
  auto conf = [&](size_t i) {
    const MapElement& e = elements[i];
    return e.score * e.class_probs[static_cast<int>(e.Label())];
  };
  std::stable_sort(order.begin(), order.end(),
                   [&](size_t a, size_t b) { return conf(a) < conf(b); });
  for (size_t i : order) {
    const MapElement& e = elements[i];
    const double c = conf(i);
    if (e.vertices.empty() || c < style.min_confidence) continue;
    cv::Scalar colour = ClassColour(e.Label());
    if (style.fade_by_confidence) colour = Lighter(colour, 0.35 + 0.65 * std::clamp(c, 0.0, 1.0));
    std::vector<Eigen::Vector2d> pts;
    for (const auto& v : e.vertices) pts.emplace_back(v.x, v.y);
    if (style.draw_ellipses)
      for (const auto& v : e.vertices)
        SigmaEllipse(canvas, {v.x, v.y}, v.b_x, v.b_y, Lighter(colour, 0.7));
    Polyline(canvas, pts, e.closed, colour, style.line_width_px);
    if (style.draw_vertices)
      for (const auto& p : pts)
        cv::circle(canvas.image(), canvas.ToFixedPixel(p, kShift), 2 << kShift, colour, cv::FILLED,
                   cv::LINE_AA, kShift);
  }
}

void DrawAgentBox(BevCanvas& canvas, const Pose2& pose, double length_m, double width_m,
                  const cv::Scalar& colour) {
  std::vector<Eigen::Vector2d> corners;
  for (const auto& c : {Eigen::Vector2d(0.5, 0.5), Eigen::Vector2d(0.5, -0.5),
                        Eigen::Vector2d(-0.5, -0.5), Eigen::Vector2d(-0.5, 0.5)})
    corners.push_back(pose.ToParent({c.x() * length_m, c.y() * width_m}));
  Polyline(canvas, corners, true, colour, 2.0);
  Polyline(canvas, {pose.ToParent({0.0, 0.0}), pose.ToParent({0.5 * length_m, 0.0})}, false, colour,
           1.0);
}

void DrawEgo(BevCanvas& canvas, double length_m, double width_m, const cv::Scalar& colour) {
  DrawAgentBox(canvas, Pose2{}, length_m, width_m, colour);
}

void DrawPrediction(BevCanvas& canvas, const AgentPrediction& prediction, const Pose2& ego_global,
                    const TrajectoryStyle& style) {
  std::vector<size_t> order(prediction.modes.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    return prediction.modes[a].probability < prediction.modes[b].probability;
  });
  for (size_t i : order) {
    const TrajectoryMode& m = prediction.modes[i];
    const double p = std::clamp(m.probability, 0.0, 1.0);
    if (!std::isfinite(m.probability)) continue;
    std::vector<Eigen::Vector2d> pts;
    for (const auto& s : m.steps) pts.push_back(ego_global.FromParent({s.x, s.y}));
    const double width = style.min_width_px + p * (style.max_width_px - style.min_width_px);
    const cv::Scalar colour = Lighter(style.colour, 0.3 + 0.7 * p);
    if (style.draw_step_scale)
      for (size_t k = 0; k < m.steps.size(); ++k)
        SigmaEllipse(canvas, pts[k], m.steps[k].b_x, m.steps[k].b_y, Lighter(colour, 0.5));
    Polyline(canvas, pts, false, colour, width);
    if (i == order.back() && !pts.empty())
      cv::circle(canvas.image(), canvas.ToFixedPixel(pts.back(), kShift), 3 << kShift, colour,
                 cv::FILLED, cv::LINE_AA, kShift);
  }
}

void DrawTrueFuture(BevCanvas& canvas, const std::vector<Eigen::Vector2d>& future_global,
                    const Pose2& ego_global, const cv::Scalar& colour) {
  for (size_t k = 0; k + 1 < future_global.size(); k += 2)
    Polyline(canvas,
             {ego_global.FromParent(future_global[k]), ego_global.FromParent(future_global[k + 1])},
             false, colour, 1.5);
  if (!future_global.empty()) {
    const cv::Point c = canvas.ToFixedPixel(ego_global.FromParent(future_global.back()), kShift);
    cv::drawMarker(canvas.image(), cv::Point(c.x >> kShift, c.y >> kShift), colour,
                   cv::MARKER_CROSS, 9, 2, cv::LINE_AA);
  }
}

void DrawGrid(BevCanvas& canvas, double spacing_m, const cv::Scalar& colour) {
  if (!(spacing_m > 0.0)) return;
  const double hx = 0.5 * canvas.view().range_x_m, hy = 0.5 * canvas.view().range_y_m;
  for (double x = -std::floor(hx / spacing_m) * spacing_m; x <= hx; x += spacing_m)
    Polyline(canvas, {{x, -hy}, {x, hy}}, false, colour, 1.0);
  for (double y = -std::floor(hy / spacing_m) * spacing_m; y <= hy; y += spacing_m)
    Polyline(canvas, {{-hx, y}, {hx, y}}, false, colour, 1.0);
}

void DrawLegend(BevCanvas& canvas) {
  cv::Mat& im = canvas.image();
  int y = im.rows - 8 - 16 * (kNumMapClasses - 1);
  for (int c = 0; c < kNumMapClasses; ++c, y += 16) {
    cv::line(im, {8, y - 4}, {28, y - 4}, ClassColour(static_cast<MapClass>(c)), 2, cv::LINE_AA);
    cv::putText(im, kMapClassNames[c], {34, y}, cv::FONT_HERSHEY_SIMPLEX, 0.4, {40, 40, 40}, 1,
                cv::LINE_AA);
  }
}

}  // namespace mapunc::viz
