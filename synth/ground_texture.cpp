// Top-down ground texture of a scene: grass, sidewalks, kerbs, asphalt and
// paint, drawn at a fixed resolution with sub-pixel polygon fill.
#include "synth/ground_texture.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

namespace mapunc::synth {
namespace {

constexpr int kShift = 3;  // fillPoly sub-pixel bits

cv::Scalar Bgr(int b, int g, int r) { return cv::Scalar(b, g, r); }

}  // namespace

GroundTexture::GroundTexture(const Vec2& area_min, const Vec2& area_max, double res)
    : origin_(area_min.x(), area_max.y()), res_(res) {
  const int w = static_cast<int>(std::ceil((area_max.x() - area_min.x()) / res));
  const int h = static_cast<int>(std::ceil((area_max.y() - area_min.y()) / res));
  image_.create(h, w, CV_8UC3);
}

cv::Point GroundTexture::Px(const Vec2& p) const {
  const double u = (p.x() - origin_.x()) / res_, v = (origin_.y() - p.y()) / res_;
  return cv::Point(static_cast<int>(std::lround(u * (1 << kShift))),
                   static_cast<int>(std::lround(v * (1 << kShift))));
}

void GroundTexture::FillPolygon(const std::vector<Vec2>& poly, const cv::Scalar& color) {
  if (poly.size() < 3) return;
  std::vector<cv::Point> pts;
  pts.reserve(poly.size());
  for (const auto& p : poly) pts.push_back(Px(p));
  const cv::Point* data = pts.data();
  const int n = static_cast<int>(pts.size());
  cv::fillPoly(image_, &data, &n, 1, color, cv::LINE_AA, kShift);  // smooth paint and kerb edges
}

void GroundTexture::Stroke(const std::vector<Vec2>& line, double width, const cv::Scalar& color) {
  if (line.size() < 2) return;
  const std::vector<Vec2> a = OffsetPolyline(line, width / 2), b = OffsetPolyline(line, -width / 2);
  for (size_t i = 1; i < line.size(); ++i) FillPolygon({a[i - 1], a[i], b[i], b[i - 1]}, color);
}

void GroundTexture::StrokeDashed(const std::vector<Vec2>& line, double width, double on, double off,
                                 const cv::Scalar& color) {
  if (on <= 0.0) return Stroke(line, width, color);
  // Split the polyline into "on" pieces by arc length.
  std::vector<Vec2> piece;
  double acc = 0.0;
  const double period = on + off;
  auto phase_on = [&](double s) { return std::fmod(s, period) < on; };
  for (size_t i = 0; i + 1 < line.size(); ++i) {
    const Vec2 d = line[i + 1] - line[i];
    const double len = d.norm();
    double t = 0.0;
    while (t < len) {
      const double s = acc + t;
      const double to_edge = period - std::fmod(s, period);
      const double to_switch = phase_on(s) ? on - std::fmod(s, period) : to_edge;
      const double step = std::min(len - t, std::max(1e-4, to_switch));
      if (phase_on(s)) {
        if (piece.empty()) piece.push_back(line[i] + d * (t / len));
        piece.push_back(line[i] + d * ((t + step) / len));
      } else if (!piece.empty()) {
        Stroke(piece, width, color);
        piece.clear();
      }
      t += step;
    }
    acc += len;
  }
  if (piece.size() >= 2) Stroke(piece, width, color);
}

void GroundTexture::DrawWorld(const World& world, Rng& rng, double paint_wear, uint64_t wear_seed) {
  const cv::Size size = image_.size();
  image_.setTo(Bgr(66, 128, 98));  // grass: clearly brighter than asphalt (a visible road edge)
  for (const auto& w : world.walkways) FillPolygon(w, Bgr(168, 172, 175));
  for (const auto& k : world.kerbs) FillPolygon(k, Bgr(205, 207, 208));
  for (const auto& s : world.surfaces) FillPolygon(s.polygon, MaterialColour(s.material));
  for (const auto& s : world.segments) FillPolygon(s.polygon, Bgr(70, 70, 72));
  // Wear and grain before the paint, so paint stays crisp: one pass adding a
  // coarse random field (bilinear between cells) and a tiled fine grain.
  {
    const int cell = 160;
    const int cw = size.width / cell + 2, ch = size.height / cell + 2;
    std::vector<float> coarse(static_cast<size_t>(cw) * ch);
    for (auto& c : coarse) c = static_cast<float>(14.0 * (rng.Uniform() - 0.5));
    std::vector<unsigned char> grain(256 * 256);
    for (auto& g : grain) g = static_cast<unsigned char>(rng.Range(0, 24));
    std::vector<float> row(size.width);
    for (int y = 0; y < size.height; ++y) {
      const int cy = y / cell;
      const float fy = static_cast<float>(y % cell) / cell;
      for (int x = 0; x < size.width; ++x) {
        const int cx = x / cell;
        const float fx = static_cast<float>(x % cell) / cell;
        const float* r0 = &coarse[static_cast<size_t>(cy) * cw + cx];
        const float* r1 = r0 + cw;
        row[x] = (1 - fy) * ((1 - fx) * r0[0] + fx * r0[1]) + fy * ((1 - fx) * r1[0] + fx * r1[1]) -
                 12.0f;
      }
      unsigned char* p = image_.ptr<unsigned char>(y);
      const unsigned char* g = &grain[static_cast<size_t>(y & 255) * 256];
      for (int x = 0; x < size.width; ++x) {
        const float add = row[x] + g[x & 255];
        for (int c = 0; c < 3; ++c) {
          const float v = p[3 * x + c] + add;
          p[3 * x + c] = static_cast<unsigned char>(v < 0.f ? 0.f : (v > 255.f ? 255.f : v));
        }
      }
    }
  }
  // Worn paint: the asphalt before the paint is kept and the paint blended back over it.
  cv::Mat bare;
  if (paint_wear > 0.0) bare = image_.clone();
  const cv::Scalar white = Bgr(228, 230, 232), yellow = Bgr(40, 185, 225);
  for (const auto& m : world.markings)
    StrokeDashed(m.line, m.width_m, m.dash_on_m, m.dash_off_m,
                 m.paint == Paint::kWhite ? white : yellow);
  for (const auto& c : world.crossings) {
    const Vec2 a = c.corners[0], b = c.corners[1];
    const Vec2 across = c.corners[2] - c.corners[1];
    const double width = across.norm();
    const Vec2 u = across / std::max(width, 1e-6);
    if (c.ladder) {
      // Two 0.3 m rails along the crossing's edges, across the road, joined by
      // 0.3 m rungs at a 1.2 m pitch (the ladders of scene-0523's crossings).
      const Vec2 along = (b - a) / std::max((b - a).norm(), 1e-6);
      for (const Vec2& edge : {a, Vec2(b - along * 0.3)})
        FillPolygon({edge, edge + along * 0.3, edge + along * 0.3 + across, edge + across}, white);
      for (double t = 0.3; t + 0.3 <= width - 0.2; t += 1.2)
        FillPolygon({a + u * t, b + u * t, b + u * (t + 0.3), a + u * (t + 0.3)}, white);
      continue;
    }
    for (double t = 0.3; t + 0.5 <= width - 0.2; t += 1.0)
      FillPolygon({a + u * t, b + u * t, b + u * (t + 0.5), a + u * (t + 0.5)}, white);
  }
  for (const auto& s : world.stop_lines)
    FillPolygon({s.corners[0], s.corners[1], s.corners[2], s.corners[3]}, white);
  if (paint_wear > 0.0) WearPaint(bare, paint_wear, wear_seed);
  for (const auto& r : world.repairs) {
    const int g = 70 + r.shade;
    if (r.line)
      Stroke(r.points, r.width_m, Bgr(g, g, g + 2));
    else
      FillPolygon(r.points, Bgr(g, g, g + 2));
  }
}

cv::Scalar GroundTexture::MaterialColour(Material m) {
  // Each about as bright as the asphalt (70, 70, 72): their colour and grain tell them apart.
  switch (m) {
    case Material::kFlushKerb:
      return Bgr(84, 85, 86);
    case Material::kGravel:
      return Bgr(78, 90, 98);
    case Material::kDryGrass:
      return Bgr(52, 92, 86);
    case Material::kPavement:
      return Bgr(88, 90, 92);
    case Material::kKerbBlackPaint:  // the one dark material: black paint on a kerb stone
      return Bgr(34, 34, 36);
    case Material::kLotAsphalt:
    default:
      return Bgr(74, 74, 76);
  }
}

void GroundTexture::WearPaint(const cv::Mat& bare, double wear, uint64_t seed) {
  // How much paint is left: a coarse field (cells of ~1.9 m: whole dashes and stretches worn
  // more than others) times fine speckle (paint lost grain by grain), mean 1 - wear.
  Rng rng(seed, "paint-wear");
  const int cell = 32;
  const int cw = image_.cols / cell + 2, ch = image_.rows / cell + 2;
  std::vector<float> coarse(static_cast<size_t>(cw) * ch);
  for (auto& c : coarse)
    c = static_cast<float>(std::clamp(1.0 - wear * rng.Uniform(0.2, 1.8), 0.05, 1.0));
  std::vector<float> speckle(256 * 256);
  for (auto& v : speckle) v = static_cast<float>(rng.Uniform(0.55, 1.45));
  for (int y = 0; y < image_.rows; ++y) {
    unsigned char* p = image_.ptr<unsigned char>(y);
    const unsigned char* b = bare.ptr<unsigned char>(y);
    const int cy = y / cell;
    const float fy = static_cast<float>(y % cell) / cell;
    for (int x = 0; x < image_.cols; ++x) {
      const unsigned char* q = p + 3 * x;
      const unsigned char* r = b + 3 * x;
      if (q[0] == r[0] && q[1] == r[1] && q[2] == r[2]) continue;  // no paint here
      const int cx = x / cell;
      const float fx = static_cast<float>(x % cell) / cell;
      const float* c0 = &coarse[static_cast<size_t>(cy) * cw + cx];
      const float* c1 = c0 + cw;
      const float keep =
          (1 - fy) * ((1 - fx) * c0[0] + fx * c0[1]) + fy * ((1 - fx) * c1[0] + fx * c1[1]);
      const float a =
          std::clamp(keep * speckle[static_cast<size_t>(y & 255) * 256 + (x & 255)], 0.0f, 1.0f);
      for (int k = 0; k < 3; ++k)
        p[3 * x + k] = static_cast<unsigned char>(r[k] + a * (q[k] - r[k]) + 0.5f);
    }
  }
}

void GroundTexture::ApplyShadows(const World& world, double light) {
  if (world.shadows.empty()) return;
  // Rasterise the shadows into a light map (255 = lit), soften, multiply, band by band over
  // the rows the shadows reach.
  int y_lo = image_.rows, y_hi = 0;
  for (const auto& poly : world.shadows)
    for (const auto& p : poly) {
      const int y = static_cast<int>((origin_.y() - p.y()) / res_);
      y_lo = std::min(y_lo, y), y_hi = std::max(y_hi, y);
    }
  y_lo = std::max(0, y_lo - 8), y_hi = std::min(image_.rows, y_hi + 9);
  if (y_lo >= y_hi) return;
  cv::Mat lit(y_hi - y_lo, image_.cols, CV_8UC1, cv::Scalar(255));
  const int dark = static_cast<int>(std::lround(255.0 * light));
  for (const auto& poly : world.shadows) {
    std::vector<cv::Point> pts;
    for (const auto& p : poly) {
      const cv::Point q = Px(p);
      pts.push_back(cv::Point(q.x, q.y - (y_lo << kShift)));
    }
    const cv::Point* data = pts.data();
    const int n = static_cast<int>(pts.size());
    cv::fillPoly(lit, &data, &n, 1, cv::Scalar(dark), cv::LINE_8, kShift);
  }
  cv::blur(lit, lit, cv::Size(5, 5));
  for (int y = y_lo; y < y_hi; ++y) {
    unsigned char* p = image_.ptr<unsigned char>(y);
    const unsigned char* l = lit.ptr<unsigned char>(y - y_lo);
    for (int x = 0; x < image_.cols; ++x) {
      if (l[x] == 255) continue;
      for (int k = 0; k < 3; ++k)
        p[3 * x + k] = static_cast<unsigned char>((p[3 * x + k] * l[x] + 127) / 255);
    }
  }
}

void GroundTexture::ApplyNightLighting(const World& world) {
  // Light = ambient + street-light pools, computed coarse and upsampled.
  const int cell = 10;  // texels per light-map cell
  const int w = image_.cols / cell + 2, h = image_.rows / cell + 2;
  cv::Mat light(h, w, CV_32FC1, cv::Scalar(0.16f));
  const double cell_m = cell * res_;
  for (const auto& p : world.street_lights) {
    const double cu = (p.x() - origin_.x()) / cell_m, cv_ = (origin_.y() - p.y()) / cell_m;
    const int r = static_cast<int>(16.0 / cell_m) + 1;
    for (int y = std::max(0, int(cv_) - r); y < std::min(h, int(cv_) + r); ++y)
      for (int x = std::max(0, int(cu) - r); x < std::min(w, int(cu) + r); ++x) {
        const double d2 = ((x - cu) * (x - cu) + (y - cv_) * (y - cv_)) * cell_m * cell_m;
        light.at<float>(y, x) += static_cast<float>(0.95 * std::exp(-d2 / (2.0 * 5.5 * 5.5)));
      }
  }
  cv::Mat light8;
  light.convertTo(light8, CV_8UC1, 128.0);  // 128 = gain 1
  for (int y0 = 0; y0 < image_.rows; y0 += 512) {
    const int rows = std::min(512, image_.rows - y0);
    const int cy0 = y0 / cell, cy1 = std::min(h, (y0 + rows) / cell + 2);
    cv::Mat band;
    cv::resize(light8(cv::Range(cy0, cy1), cv::Range::all()), band,
               cv::Size(w * cell, (cy1 - cy0) * cell), 0, 0, cv::INTER_LINEAR);
    cv::Mat g = band(cv::Rect(0, y0 - cy0 * cell, image_.cols, rows));
    cv::Mat g3;
    cv::Mat chans[3] = {g * 0.85, g * 0.95, g};  // warm (sodium-ish) tint
    cv::merge(chans, 3, g3);
    cv::Mat roi = image_(cv::Rect(0, y0, image_.cols, rows));
    cv::multiply(roi, g3, roi, 1.0 / 128.0);
  }
}

void GroundTexture::ApplyWet() {
  // Wet asphalt and paving read darker and lower in contrast.
  image_.convertTo(image_, -1, 0.78, 8.0);
}

Eigen::Matrix3d GroundTexture::WorldFromTexel() const {
  Eigen::Matrix3d a;
  a << res_, 0, origin_.x(), 0, -res_, origin_.y(), 0, 0, 1;
  return a;
}

}  // namespace mapunc::synth
