#include "viz/map_drawing.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <opencv2/imgproc.hpp>
#include <optional>
#include <utility>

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

// Half-axes of the 1-sigma ellipse of an axis-aligned Laplace, in pixels: the image's u axis is
// -y and its v axis is -x, so the horizontal half-axis is sigma_y and the vertical one sigma_x.
// Drawn at least kMinEllipsePx so that a sure vertex still shows a (small) ellipse.
constexpr double kMinEllipsePx = 1.5;
std::optional<cv::Size> EllipseAxes(const BevCanvas& canvas, double b_x, double b_y) {
  if (!(b_x > 0.0) || !(b_y > 0.0) || !std::isfinite(b_x) || !std::isfinite(b_y))
    return std::nullopt;
  const double f = static_cast<double>(1 << kShift), lim = 1e5;
  auto px = [&](double b) {
    return static_cast<int>(std::clamp(std::sqrt(2.0) * b * canvas.PxPerM(), kMinEllipsePx, lim) *
                            f);
  };
  return cv::Size(px(b_y), px(b_x));
}

// Translucent filled ellipses with a darker outline, drawn under the lines: the fill shows the
// area at every size, the outline where one sigma ends.
void SigmaEllipses(BevCanvas& canvas, const std::vector<std::pair<Eigen::Vector2d, cv::Size>>& e,
                   const std::vector<cv::Scalar>& colours) {
  if (e.empty()) return;
  cv::Mat overlay = canvas.image().clone();
  for (size_t i = 0; i < e.size(); ++i)
    cv::ellipse(overlay, canvas.ToFixedPixel(e[i].first, kShift), e[i].second, 0.0, 0.0, 360.0,
                Lighter(colours[i], 0.45), cv::FILLED, cv::LINE_AA, kShift);
  cv::addWeighted(overlay, 0.5, canvas.image(), 0.5, 0.0, canvas.image());
  for (size_t i = 0; i < e.size(); ++i)
    cv::ellipse(canvas.image(), canvas.ToFixedPixel(e[i].first, kShift), e[i].second, 0.0, 0.0,
                360.0, Lighter(colours[i], 0.75), 1, cv::LINE_AA, kShift);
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
  auto colour_of = [&](size_t i) {
    const cv::Scalar colour = ClassColour(elements[i].Label());
    return style.fade_by_confidence ? Lighter(colour, 0.35 + 0.65 * std::clamp(conf(i), 0.0, 1.0))
                                    : colour;
  };
  auto shown = [&](size_t i) {
    return !elements[i].vertices.empty() && conf(i) >= style.min_confidence;
  };
  if (style.draw_ellipses) {
    std::vector<std::pair<Eigen::Vector2d, cv::Size>> ellipses;
    std::vector<cv::Scalar> colours;
    for (size_t i : order) {
      if (!shown(i)) continue;
      for (const auto& v : elements[i].vertices)
        if (const auto axes = EllipseAxes(canvas, v.b_x, v.b_y)) {
          ellipses.emplace_back(Eigen::Vector2d(v.x, v.y), *axes);
          colours.push_back(colour_of(i));
        }
    }
    SigmaEllipses(canvas, ellipses, colours);
  }
  for (size_t i : order) {
    if (!shown(i)) continue;
    const MapElement& e = elements[i];
    const cv::Scalar colour = colour_of(i);
    std::vector<Eigen::Vector2d> pts;
    for (const auto& v : e.vertices) pts.emplace_back(v.x, v.y);
    Polyline(canvas, pts, e.closed, colour, style.line_width_px);
    if (style.draw_vertices)
      for (const auto& p : pts)
        cv::circle(canvas.image(), canvas.ToFixedPixel(p, kShift), 2 << kShift, colour, cv::FILLED,
                   cv::LINE_AA, kShift);
  }
}

void DrawTruthLines(BevCanvas& canvas, const std::vector<MapElement>& truth,
                    const cv::Scalar& colour) {
  for (const auto& e : truth) {
    std::vector<Eigen::Vector2d> pts;
    for (const auto& v : e.vertices) pts.emplace_back(v.x, v.y);
    Polyline(canvas, pts, e.closed, colour, 1.0);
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
    if (style.draw_step_scale) {
      // Every third step, so the growth along the horizon reads without a solid band.
      std::vector<std::pair<Eigen::Vector2d, cv::Size>> ellipses;
      for (size_t k = 2; k < m.steps.size(); k += 3)
        if (const auto axes = EllipseAxes(canvas, m.steps[k].b_x, m.steps[k].b_y))
          ellipses.emplace_back(pts[k], *axes);
      SigmaEllipses(canvas, ellipses, std::vector<cv::Scalar>(ellipses.size(), colour));
    }
    Polyline(canvas, pts, false, colour, width);
    if (i == order.back() && !pts.empty())
      cv::circle(canvas.image(), canvas.ToFixedPixel(pts.back(), kShift), 3 << kShift, colour,
                 cv::FILLED, cv::LINE_AA, kShift);
  }
  if (!style.label_probabilities) return;
  for (const auto& m : prediction.modes) {
    if (m.steps.empty() || !(m.probability >= style.min_labelled_probability)) continue;
    const cv::Point2d end =
        canvas.ToPixel(ego_global.FromParent({m.steps.back().x, m.steps.back().y}));
    char text[16];
    std::snprintf(text, sizeof(text), "%.2f", m.probability);
    cv::putText(canvas.image(), text,
                cv::Point(static_cast<int>(end.x) + 4, static_cast<int>(end.y)),
                cv::FONT_HERSHEY_SIMPLEX, 0.35, Lighter(style.colour, 0.9), 1, cv::LINE_AA);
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

}  // namespace mapunc::viz
