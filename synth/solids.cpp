// Solids of the generated images (see solids.hpp).
#include "synth/solids.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <utility>

#include "synth/rng.hpp"

namespace mapunc::synth {
namespace {

constexpr double kNear = 0.15;  // near clipping plane (m)

Vec3 ToVec(const std::array<unsigned char, 3>& c) { return Vec3(c[0], c[1], c[2]); }

}  // namespace

Eigen::Matrix3d RotZ(double yaw) {
  Eigen::Matrix3d r;
  const double c = std::cos(yaw), s = std::sin(yaw);
  r << c, -s, 0, s, c, 0, 0, 0, 1;
  return r;
}

std::vector<Solid> StaticSolids(const World& world) {
  std::vector<Solid> statics;
  int id = 1000000;
  for (const auto& b : world.buildings) {
    Solid s;
    s.pose = b.pose;
    s.half_l = b.length_m / 2;
    s.half_w = b.width_m / 2;
    s.id = id++;
    const Vec3 c = ToVec(b.bgr);
    s.parts.push_back(
        {-s.half_l, s.half_l, -s.half_w, s.half_w, 0.0, b.height_m, c, c * 0.7, Part::kWindows});
    statics.push_back(s);
  }
  for (const auto& p : world.street_lights) {
    Solid s;
    s.pose = {p.x(), p.y(), 0.0};
    s.half_l = s.half_w = 0.3;
    s.id = id++;
    const Vec3 grey(105, 105, 110);
    s.parts.push_back({-0.08, 0.08, -0.08, 0.08, 0.0, 6.5, grey, grey, Part::kNone});
    s.parts.push_back({-0.3, 0.3, -0.18, 0.18, 6.5, 6.75, grey, grey, Part::kLamp});
    statics.push_back(s);
  }
  for (const auto& t : world.trees) {
    Solid s;
    s.pose = {t.position.x(), t.position.y(), 0.0};
    // Ordered by the trunk: a car parked under the crown, nearer than the trunk, is drawn
    // over the tree, one beyond it under it.
    s.half_l = s.half_w = 0.3;
    s.id = id++;
    const Vec3 bark(45, 60, 80), leaves(55, 100, 62);
    const double r = t.crown_radius_m, core = 0.72 * r;
    s.parts.push_back(
        {-0.15, 0.15, -0.15, 0.15, 0.0, t.crown_bottom_m + 0.5, bark, bark, Part::kNone});
    // The crown as two crossed boxes: rounder than one from every side.
    s.parts.push_back(
        {-r, r, -core, core, t.crown_bottom_m, t.crown_top_m, leaves, leaves * 1.1, Part::kNone});
    s.parts.push_back({-core, core, -r, r, t.crown_bottom_m + 0.3, t.crown_top_m - 0.3,
                       leaves * 0.9, leaves * 1.1, Part::kNone});
    statics.push_back(s);
  }
  return statics;
}

Solid AgentSolid(const RenderBox& b) {
  Solid s;
  s.pose = b.pose;
  s.id = b.id;
  const double L = b.length_m / 2, W = b.width_m / 2, H = b.height_m;
  s.half_l = L;
  s.half_w = W;
  const Vec3 c = ToVec(b.bgr);
  const Vec3 dark(25, 25, 28), glass(70, 58, 50);
  switch (b.kind) {
    case AgentKind::kPedestrian: {
      const Vec3 legs(45, 40, 40), skin(120, 150, 195);
      s.parts.push_back(
          {-0.25 * L, 0.25 * L, -0.6 * W, 0.6 * W, 0.0, 0.47 * H, legs, legs, Part::kNone});
      s.parts.push_back({-0.5 * L, 0.5 * L, -W, W, 0.47 * H, 0.84 * H, c, c, Part::kNone});
      s.parts.push_back({-0.12, 0.12, -0.11, 0.11, 0.86 * H, H, skin, skin * 0.6, Part::kNone});
      break;
    }
    case AgentKind::kTruck: {
      const Vec3 cargo(205, 205, 200);
      s.parts.push_back({-L + 0.4, L - 0.4, -W + 0.1, W - 0.1, 0.0, 0.6, dark, dark, Part::kNone});
      s.parts.push_back({-L, L - 2.2, -W, W, 0.55, H, cargo, cargo * 0.9, Part::kVehicleLights});
      s.parts.push_back({L - 2.1, L, -W, W, 0.55, 0.8 * H, c, c, Part::kVehicleLights});
      break;
    }
    case AgentKind::kBus: {
      s.parts.push_back({-L + 0.6, L - 0.6, -W + 0.1, W - 0.1, 0.0, 0.5, dark, dark, Part::kNone});
      s.parts.push_back({-L, L, -W, W, 0.35, H, c, c * 0.85, Part::kVehicleLights});
      s.parts.push_back(
          {-L + 0.4, L - 0.2, -W - 0.02, W + 0.02, 1.3, 2.5, glass, c * 0.85, Part::kNone});
      break;
    }
    case AgentKind::kCar:
    default: {
      s.parts.push_back(
          {-L + 0.35, L - 0.35, -W + 0.08, W - 0.08, 0.0, 0.38, dark, dark, Part::kNone});
      s.parts.push_back({-L, L, -W, W, 0.25, 0.55 * H, c, c, Part::kVehicleLights});
      s.parts.push_back(
          {-0.62 * L, 0.42 * L, -0.9 * W, 0.9 * W, 0.55 * H, H, glass, c, Part::kNone});
      break;
    }
  }
  return s;
}

/// Light on a surface point for the current condition (1 = full daylight).
double SolidPainter::Lighting(const CameraView& f, const Vec3& p, const Vec3& n) const {
  if (!weather_) return 1.0;
  const Vec3 sun = Vec3(0.35, 0.25, 0.9).normalized();
  double l = style_.ambient + style_.sun * std::max(0.0, n.dot(sun)) + (n.z() > 0.5 ? 0.08 : 0.0);
  if (cond_ == Condition::kNight) {
    const Vec2 e = f.ego.FromParent(Vec2(p.x(), p.y()));
    l += 0.22 * HeadlightOnGround(e.x(), e.y());
    double best = 1e9;
    for (const auto& s : world_.street_lights)
      best = std::min(best, (s - Vec2(p.x(), p.y())).squaredNorm());
    l += 0.5 * std::exp(-best / (2.0 * 6.0 * 6.0));
  }
  return l;
}

/// Returns false when the face is entirely off the image (nothing drawn).
bool SolidPainter::FillFace(cv::Mat& img, const CameraView& f, const std::array<Vec3, 4>& world_pts,
                            const cv::Scalar& col) const {
  // Camera frame, clip at the near plane (a quad stays convex, at most 5
  // corners), project.
  Vec3 in[4];
  for (int i = 0; i < 4; ++i) in[i] = f.Rcw * (world_pts[i] - f.C);
  Vec3 clipped[5];
  int m = 0;
  for (int i = 0; i < 4; ++i) {
    const Vec3& a = in[i];
    const Vec3& b = in[(i + 1) % 4];
    const bool ia = a.z() >= kNear, ib = b.z() >= kNear;
    if (ia) clipped[m++] = a;
    if (ia != ib) {
      const double t = (kNear - a.z()) / (b.z() - a.z());
      clipped[m++] = a + t * (b - a);
    }
  }
  if (m < 3) return false;
  const CameraCalibration& c = *f.cam;
  cv::Point px[5];
  double umin = 1e18, umax = -1e18, vmin = 1e18, vmax = -1e18;
  for (int i = 0; i < m; ++i) {
    const Vec3& q = clipped[i];
    const double u = c.fx * q.x() / q.z() + c.cx, v = c.fy * q.y() / q.z() + c.cy;
    umin = std::min(umin, u), umax = std::max(umax, u), vmin = std::min(vmin, v),
    vmax = std::max(vmax, v);
    const double cu = std::clamp(u, -2e5, 2e5), cvv = std::clamp(v, -2e5, 2e5);
    px[i] =
        cv::Point(static_cast<int>(std::lround(cu * 16)), static_cast<int>(std::lround(cvv * 16)));
  }
  if (umax < 0 || vmax < 0 || umin > c.width || vmin > c.height) return false;
  cv::fillConvexPoly(img, px, m, col, cv::LINE_AA, 4);
  return true;
}

cv::Scalar SolidPainter::Shade(const CameraView& f, const Vec3& base, const Vec3& p, const Vec3& n,
                               double dist) const {
  const double l = Lighting(f, p, n);
  const double a = 1.0 - std::exp(-dist / style_.fog_m);
  const Vec3 c = base * l * (1.0 - a) + style_.haze * a;
  return cv::Scalar(Sat(c[0]), Sat(c[1]), Sat(c[2]));
}

void SolidPainter::DrawSolid(cv::Mat& img, const CameraView& f, const Solid& s) const {
  const Eigen::Matrix3d R = RotZ(s.pose.yaw);
  const Vec3 o(s.pose.x, s.pose.y, 0.0);
  for (const Part& p : s.parts) {
    auto W = [&](double x, double y, double z) { return Vec3(R * Vec3(x, y, z) + o); };
    // Faces: +x (front), -x (rear), +y (left), -y (right), top.
    struct Face {
      Vec3 n_local;
      std::array<Vec3, 4> c;
      int which;  // 0 front, 1 rear, 2 left, 3 right, 4 top
    };
    const Face faces[5] = {
        {Vec3(1, 0, 0),
         {Vec3(p.x1, p.y0, p.z0), Vec3(p.x1, p.y1, p.z0), Vec3(p.x1, p.y1, p.z1),
          Vec3(p.x1, p.y0, p.z1)},
         0},
        {Vec3(-1, 0, 0),
         {Vec3(p.x0, p.y1, p.z0), Vec3(p.x0, p.y0, p.z0), Vec3(p.x0, p.y0, p.z1),
          Vec3(p.x0, p.y1, p.z1)},
         1},
        {Vec3(0, 1, 0),
         {Vec3(p.x1, p.y1, p.z0), Vec3(p.x0, p.y1, p.z0), Vec3(p.x0, p.y1, p.z1),
          Vec3(p.x1, p.y1, p.z1)},
         2},
        {Vec3(0, -1, 0),
         {Vec3(p.x0, p.y0, p.z0), Vec3(p.x1, p.y0, p.z0), Vec3(p.x1, p.y0, p.z1),
          Vec3(p.x0, p.y0, p.z1)},
         3},
        {Vec3(0, 0, 1),
         {Vec3(p.x0, p.y0, p.z1), Vec3(p.x1, p.y0, p.z1), Vec3(p.x1, p.y1, p.z1),
          Vec3(p.x0, p.y1, p.z1)},
         4},
    };
    for (const Face& fc : faces) {
      std::array<Vec3, 4> pts;
      Vec3 centre = Vec3::Zero();
      for (int k = 0; k < 4; ++k) {
        pts[k] = W(fc.c[k].x(), fc.c[k].y(), fc.c[k].z());
        centre += pts[k];
      }
      centre /= 4.0;
      const Vec3 n = R * fc.n_local;
      if (n.dot(centre - f.C) >= 0.0) continue;  // back face
      const double dist = (centre - f.C).norm();
      const Vec3& base = fc.which == 4 ? p.top_bgr : p.side_bgr;
      if (p.extra == Part::kLamp && cond_ == Condition::kNight && weather_) {
        FillFace(img, f, pts, cv::Scalar(200, 240, 255));
        continue;
      }
      // Lights and windows lie on the face: none of them shows when it does not.
      if (!FillFace(img, f, pts, Shade(f, base, centre, n, dist))) continue;
      if (p.extra == Part::kVehicleLights && (fc.which == 0 || fc.which == 1) && dist < 90.0)
        DrawVehicleLights(img, f, p, fc.which == 0, W, n, dist);
      if (p.extra == Part::kWindows && fc.which < 4 && dist < 90.0)
        DrawWindows(img, f, s, p, fc.which, W, n, dist);
    }
  }
}

template <typename ToWorld>
void SolidPainter::DrawVehicleLights(cv::Mat& img, const CameraView& f, const Part& p, bool front,
                                     ToWorld W, const Vec3& n, double dist) const {
  const bool night = cond_ == Condition::kNight && weather_;
  const double x = front ? p.x1 + 0.01 : p.x0 - 0.01;
  const double zb = p.z0 + 0.45 * (p.z1 - p.z0), zt = p.z0 + 0.8 * (p.z1 - p.z0);
  const double w = std::min(0.35, 0.25 * (p.y1 - p.y0));
  cv::Scalar col;
  if (front)
    col = night ? cv::Scalar(255, 255, 250) : Shade(f, Vec3(215, 220, 225), Vec3(0, 0, 0), n, dist);
  else
    col = night ? cv::Scalar(50, 50, 255) : Shade(f, Vec3(30, 30, 170), Vec3(0, 0, 0), n, dist);
  for (int side : {-1, 1}) {
    const double ya = side > 0 ? p.y1 - 0.08 - w : p.y0 + 0.08;
    const double yb = ya + w;
    FillFace(img, f, {W(x, ya, zb), W(x, yb, zb), W(x, yb, zt), W(x, ya, zt)}, col);
  }
}

template <typename ToWorld>
void SolidPainter::DrawWindows(cv::Mat& img, const CameraView& f, const Solid& s, const Part& p,
                               int which, ToWorld W, const Vec3& n, double dist) const {
  const bool night = cond_ == Condition::kNight && weather_;
  const bool along_x = which >= 2;  // left/right faces span x
  const double a0 = along_x ? p.x0 : p.y0, a1 = along_x ? p.x1 : p.y1;
  const double fixed = which == 0   ? p.x1 + 0.02
                       : which == 1 ? p.x0 - 0.02
                       : which == 2 ? p.y1 + 0.02
                                    : p.y0 - 0.02;
  const cv::Scalar day_col =
      night ? cv::Scalar() : Shade(f, Vec3(95, 80, 70), Vec3(0, 0, 0), n, dist);
  int k = 0;
  for (double z = 1.2; z + 1.6 < p.z1; z += 3.2) {
    for (double a = a0 + 1.2; a + 1.3 < a1 - 0.8; a += 2.7, ++k) {
      const uint64_t h = Mix64(static_cast<uint64_t>(s.id) * 7919 + which * 131 + k);
      cv::Scalar col;
      if (night) {
        if ((h & 7) < 3)
          col = cv::Scalar(90, 190, 240);
        else
          col = cv::Scalar(18, 15, 14);
      } else {
        col = day_col;
      }
      auto P = [&](double u, double zz) { return along_x ? W(u, fixed, zz) : W(fixed, u, zz); };
      FillFace(img, f, {P(a, z), P(a + 1.3, z), P(a + 1.3, z + 1.5), P(a, z + 1.5)}, col);
    }
  }
}

void SolidPainter::DrawFarToNear(cv::Mat& img, const CameraView& f,
                                 const std::vector<Solid>& statics,
                                 const std::vector<Solid>& agents) const {
  std::vector<std::pair<double, const Solid*>> order;
  auto consider = [&](const Solid& s) {
    const Vec2 c(f.C.x(), f.C.y());
    const Vec2 local = s.pose.FromParent(c);
    const Vec2 clamped(std::clamp(local.x(), -s.half_l, s.half_l),
                       std::clamp(local.y(), -s.half_w, s.half_w));
    const double d = (local - clamped).norm();
    if (d > 150.0) return;
    // Entirely behind the camera?
    const Vec3 cc = f.Rcw * (Vec3(s.pose.x, s.pose.y, 1.0) - f.C);
    if (cc.z() < -(std::hypot(s.half_l, s.half_w) + 1.0)) return;
    order.push_back({d, &s});
  };
  for (const auto& s : statics) consider(s);
  for (const auto& s : agents) consider(s);
  std::stable_sort(order.begin(), order.end(), [](const auto& a, const auto& b) {
    if (a.first != b.first) return a.first > b.first;
    return a.second->id < b.second->id;
  });
  for (const auto& [d, s] : order) DrawSolid(img, f, *s);
}

}  // namespace mapunc::synth
