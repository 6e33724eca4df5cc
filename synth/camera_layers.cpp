// Per-camera layers of the renderer (see camera_layers.hpp).
#include "synth/camera_layers.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <vector>

namespace mapunc::synth {

CamLayer MakeCameraLayer(const CameraCalibration& cam, const Style& style, Condition cond,
                         bool weather) {
  CamLayer L;
  const int W = cam.width, H = cam.height;
  const Eigen::Matrix3d R = cam.sensor_to_ego.rotation.toRotationMatrix();
  const Vec3 t = cam.sensor_to_ego.translation;
  std::vector<double> dist(static_cast<size_t>(W) * H, -1.0);
  auto ground_point = [&](int u, int v) {
    const Vec3 d = R * Vec3((u - cam.cx) / cam.fx, (v - cam.cy) / cam.fy, 1.0);
    return Vec3(t + (t.z() / -d.z()) * d);
  };
  int r0 = H, r1 = 0;
  for (int v = 0; v < H; ++v)
    for (int u = 0; u < W; ++u) {
      const Vec3 d = R * Vec3((u - cam.cx) / cam.fx, (v - cam.cy) / cam.fy, 1.0);
      const size_t i = static_cast<size_t>(v) * W + u;
      if (d.z() < -1e-6) {
        const double s = t.z() / -d.z();
        const Vec3 g = t + s * d;
        const double dd = std::hypot(g.x() - t.x(), g.y() - t.y());
        if (dd < 400.0) {
          dist[i] = dd;
          r0 = std::min(r0, v);
          continue;
        }
      }
      r1 = std::max(r1, v + 1);
    }
  L.r0 = std::min(r0, H - 1);
  L.r1 = r1;
  L.r_near = H;
  for (int v = H - 1; v >= L.r0; --v) {
    const double d = dist[static_cast<size_t>(v) * W + W / 2];
    if (d < 0.0 || d > kNearBandM) break;
    L.r_near = v;
  }
  L.sky = cv::Mat(std::max(1, r1), W, CV_8UC3, cv::Scalar(0, 0, 0));
  L.sky_mask = cv::Mat(std::max(1, r1), W, CV_8UC1, cv::Scalar(0));
  for (int v = 0; v < r1; ++v)
    for (int u = 0; u < W; ++u) {
      const size_t i = static_cast<size_t>(v) * W + u;
      if (dist[i] >= 0.0) continue;
      const Vec3 d = (R * Vec3((u - cam.cx) / cam.fx, (v - cam.cy) / cam.fy, 1.0)).normalized();
      const double e = std::clamp(std::asin(std::max(-1.0, std::min(1.0, d.z()))) / 0.45, 0.0, 1.0);
      const Vec3 col = style.sky_horizon + (style.sky_zenith - style.sky_horizon) * std::sqrt(e);
      L.sky.at<cv::Vec3b>(v, u) = cv::Vec3b(Sat(col[0]), Sat(col[1]), Sat(col[2]));
      L.sky_mask.at<unsigned char>(v, u) = 255;
    }
  const int gh = H - L.r0;
  L.fog_keep = cv::Mat(gh, W, CV_8UC3);
  L.fog_add = cv::Mat(gh, W, CV_8UC3);
  const bool night = weather && cond == Condition::kNight;
  if (night) L.gain = cv::Mat(gh, W, CV_8UC3);
  for (int v = L.r0; v < H; ++v)
    for (int u = 0; u < W; ++u) {
      const size_t i = static_cast<size_t>(v) * W + u;
      const double dd = dist[i] >= 0.0 ? dist[i] : 400.0;
      const double a = 1.0 - std::exp(-dd / style.fog_m);
      const unsigned char keep = Sat(255.0 * (1.0 - a));
      L.fog_keep.at<cv::Vec3b>(v - L.r0, u) = cv::Vec3b(keep, keep, keep);
      L.fog_add.at<cv::Vec3b>(v - L.r0, u) =
          cv::Vec3b(Sat(style.haze[0] * a), Sat(style.haze[1] * a), Sat(style.haze[2] * a));
      if (night) {
        double gw = 1.0, gr = 1.0;
        if (dist[i] >= 0.0) {
          const Vec3 g = ground_point(u, v);
          gw += HeadlightOnGround(g.x(), g.y());
          if (g.x() < -0.5)
            gr += 1.2 * std::exp(-std::hypot(g.x() + 0.5, g.y()) / 2.0);  // tail lights
        }
        L.gain.at<cv::Vec3b>(v - L.r0, u) =
            cv::Vec3b(Sat(32 * gw * 0.92), Sat(32 * gw * 0.97), Sat(32 * gw * gr));
      }
    }
  return L;
}

/// Night headlight gain and distance haze on ground row v.
void LightRow(const CamLayer& L, int v, unsigned char* __restrict o) {
  const int n = L.fog_keep.cols * 3;
  const unsigned char* __restrict keep = L.fog_keep.ptr<unsigned char>(v - L.r0);
  const unsigned char* __restrict add = L.fog_add.ptr<unsigned char>(v - L.r0);
  if (!L.gain.empty()) {  // night: headlight gain (32 = 1), then haze
    const unsigned char* __restrict g = L.gain.ptr<unsigned char>(v - L.r0);
    for (int i = 0; i < n; ++i) {
      unsigned c = (o[i] * static_cast<unsigned>(g[i]) + 16u) >> 5;
      c = (c > 255u ? 255u : c) * static_cast<unsigned>(keep[i]) + 128u;
      c = ((c + (c >> 8)) >> 8) + add[i];
      o[i] = static_cast<unsigned char>(c > 255u ? 255u : c);
    }
    return;
  }
  for (int i = 0; i < n; ++i) {
    unsigned c = o[i] * static_cast<unsigned>(keep[i]) + 128u;  // keep 255 = 1
    c = ((c + (c >> 8)) >> 8) + add[i];
    o[i] = static_cast<unsigned char>(c > 255u ? 255u : c);
  }
}

void CopySky(const CamLayer& L, cv::Mat& out) {
  const int W = out.cols;
  for (int v = 0; v < L.r1; ++v) {
    unsigned char* o = out.ptr<unsigned char>(v);
    const unsigned char* sky = L.sky.ptr<unsigned char>(v);
    if (v < L.r0) {
      std::memcpy(o, sky, static_cast<size_t>(W) * 3);
      continue;
    }
    const unsigned char* m = L.sky_mask.ptr<unsigned char>(v);
    for (int u = 0; u < W; ++u)
      if (m[u]) o[3 * u] = sky[3 * u], o[3 * u + 1] = sky[3 * u + 1], o[3 * u + 2] = sky[3 * u + 2];
  }
}

}  // namespace mapunc::synth
