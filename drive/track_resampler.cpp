#include "drive/track_resampler.hpp"

#include <algorithm>
#include <cmath>
#include <map>

namespace mapunc::drive {

namespace {

// Cubic Hermite basis on [0, 1] and its derivative.
void Hermite(double u, double h[4], double dh[4]) {
  const double u2 = u * u, u3 = u2 * u;
  h[0] = 2 * u3 - 3 * u2 + 1;
  h[1] = u3 - 2 * u2 + u;
  h[2] = -2 * u3 + 3 * u2;
  h[3] = u3 - u2;
  dh[0] = 6 * u2 - 6 * u;
  dh[1] = 3 * u2 - 4 * u + 1;
  dh[2] = -6 * u2 + 6 * u;
  dh[3] = 3 * u2 - 2 * u;
}

}  // namespace

TrackResampler::TrackResampler(const SceneInfo& scene, const ResampleOptions& options)
    : scene_(&scene), options_(options) {
  if (!scene.samples.empty()) {
    const int64_t t0 = scene.samples.front().stamp_ns();
    const int64_t t1 = scene.samples.back().stamp_ns();
    const double period_ns = 1e9 / options_.rate_hz;
    for (int64_t k = 0;; ++k) {
      const int64_t t = t0 + static_cast<int64_t>(std::llround(k * period_ns));
      if (t > t1) break;
      ticks_.push_back(t);
    }
  }
  std::map<uint32_t, Track> by_id;
  for (const Sample& s : scene.samples)
    for (const Annotation& a : s.annotations) {
      Track& tr = by_id[a.instance_id];
      tr.id = a.instance_id;
      tr.cls = a.cls;
      tr.keys.push_back({s.stamp_ns(), a.translation, a.yaw(), a.size_wlh});
    }
  const int64_t max_gap_ns = static_cast<int64_t>(std::llround(options_.max_gap_s * 1e9));
  std::vector<Track> runs;
  for (auto& [id, whole] : by_id) {
    std::stable_sort(whole.keys.begin(), whole.keys.end(),
                     [](const Key& a, const Key& b) { return a.t_ns < b.t_ns; });
    // Split at long gaps: each continuous run is interpolated on its own.
    Track run{whole.id, whole.cls, {}, {}};
    for (const Key& k : whole.keys) {
      if (!run.keys.empty() && k.t_ns - run.keys.back().t_ns > max_gap_ns) {
        runs.push_back(std::move(run));
        run = Track{whole.id, whole.cls, {}, {}};
      }
      run.keys.push_back(k);
    }
    runs.push_back(std::move(run));
  }
  for (Track& tr : runs) {
    const size_t n = tr.keys.size();
    tr.tangents.assign(n, Eigen::Vector3d::Zero());
    if (n == 2) {
      const double dt = 1e-9 * static_cast<double>(tr.keys[1].t_ns - tr.keys[0].t_ns);
      if (dt > 0) tr.tangents[0] = tr.tangents[1] = (tr.keys[1].p - tr.keys[0].p) / dt;
    }
    // Three keys: the derivative of the quadratic through them (central
    // difference for even spacing; second-order one-sided at the ends).
    for (size_t i = 0; i < n && n >= 3; ++i) {
      const size_t a = i == 0 ? 0 : (i + 1 == n ? n - 3 : i - 1);
      const Key &k0 = tr.keys[a], &k1 = tr.keys[a + 1], &k2 = tr.keys[a + 2];
      const double t = 1e-9 * static_cast<double>(tr.keys[i].t_ns);
      const double t0 = 1e-9 * static_cast<double>(k0.t_ns),
                   t1 = 1e-9 * static_cast<double>(k1.t_ns),
                   t2 = 1e-9 * static_cast<double>(k2.t_ns);
      if (t1 <= t0 || t2 <= t1) continue;
      tr.tangents[i] = k0.p * ((2 * t - t1 - t2) / ((t0 - t1) * (t0 - t2))) +
                       k1.p * ((2 * t - t0 - t2) / ((t1 - t0) * (t1 - t2))) +
                       k2.p * ((2 * t - t0 - t1) / ((t2 - t0) * (t2 - t1)));
    }
    tracks_.push_back(std::move(tr));
  }
}

Eigen::Vector3d TrackResampler::PositionOf(const Track& tr, int64_t t_ns) const {
  const auto& k = tr.keys;
  if (t_ns <= k.front().t_ns) return k.front().p;
  if (t_ns >= k.back().t_ns) return k.back().p;
  const size_t i = std::upper_bound(k.begin(), k.end(), t_ns,
                                    [](int64_t t, const Key& key) { return t < key.t_ns; }) -
                   k.begin() - 1;
  const double span = 1e-9 * static_cast<double>(k[i + 1].t_ns - k[i].t_ns);
  const double u = 1e-9 * static_cast<double>(t_ns - k[i].t_ns) / span;
  if (options_.method == InterpolationMethod::kLinear) return k[i].p + u * (k[i + 1].p - k[i].p);
  double h[4], dh[4];
  Hermite(u, h, dh);
  return h[0] * k[i].p + h[1] * span * tr.tangents[i] + h[2] * k[i + 1].p +
         h[3] * span * tr.tangents[i + 1];
}

AgentState TrackResampler::StateOf(const Track& tr, int64_t t_ns) const {
  const auto& k = tr.keys;
  AgentState s;
  s.id = tr.id;
  s.cls = tr.cls;
  Eigen::Vector3d p, v = Eigen::Vector3d::Zero();
  double yaw;
  size_t nearest;
  const int64_t tc = std::clamp(t_ns, k.front().t_ns, k.back().t_ns);
  if (k.size() == 1) {
    p = k[0].p;
    yaw = k[0].yaw;
    nearest = 0;
  } else {
    size_t i = std::upper_bound(k.begin(), k.end(), tc,
                                [](int64_t t, const Key& key) { return t < key.t_ns; }) -
               k.begin();
    i = std::clamp<size_t>(i, 1, k.size() - 1) - 1;  // segment [i, i+1]
    const double span = 1e-9 * static_cast<double>(k[i + 1].t_ns - k[i].t_ns);
    const double u = span > 0 ? 1e-9 * static_cast<double>(tc - k[i].t_ns) / span : 0.0;
    yaw = WrapAngle(k[i].yaw + u * WrapAngle(k[i + 1].yaw - k[i].yaw));
    nearest = u < 0.5 ? i : i + 1;
    if (options_.method == InterpolationMethod::kLinear) {
      p = PositionOf(tr, tc);
      // Central differences of the resampled path (np.gradient), one-sided at the ends.
      const int64_t h = static_cast<int64_t>(std::llround(1e9 / options_.rate_hz));
      const int64_t ta = std::max(tc - h, k.front().t_ns), tb = std::min(tc + h, k.back().t_ns);
      if (tb > ta) v = (PositionOf(tr, tb) - PositionOf(tr, ta)) / (1e-9 * (tb - ta));
    } else {
      double hb[4], dh[4];
      Hermite(u, hb, dh);
      p = hb[0] * k[i].p + hb[1] * span * tr.tangents[i] + hb[2] * k[i + 1].p +
          hb[3] * span * tr.tangents[i + 1];
      if (span > 0)
        v = (dh[0] * k[i].p + dh[2] * k[i + 1].p) / span + dh[1] * tr.tangents[i] +
            dh[3] * tr.tangents[i + 1];
    }
  }
  // Within half a tick outside the span: hold the end state, moved by its velocity.
  p += v * (1e-9 * static_cast<double>(t_ns - tc));
  s.x_m = p.x();
  s.y_m = p.y();
  s.z_m = p.z();
  s.yaw_rad = yaw;
  s.vx_mps = v.x();
  s.vy_mps = v.y();
  s.width_m = k[nearest].size_wlh.x();
  s.length_m = k[nearest].size_wlh.y();
  s.height_m = k[nearest].size_wlh.z();
  s.existence_prob = 1.0;
  return s;
}

TrackedObjects TrackResampler::TracksAt(int64_t t_ns) const {
  TrackedObjects out;
  out.stamp_ns = t_ns;
  const int64_t tol = static_cast<int64_t>(std::llround(0.5e9 / options_.rate_hz));
  for (const Track& tr : tracks_) {
    if (t_ns < tr.keys.front().t_ns - tol || t_ns > tr.keys.back().t_ns + tol) continue;
    // A single annotation is a track only at the tick nearest to it.
    out.agents.push_back(StateOf(tr, t_ns));
  }
  return out;
}

EgoState TrackResampler::EgoAt(int64_t t_ns) const {
  EgoState e;
  e.stamp_ns = t_ns;
  e.pose = scene_->EgoPoseAt(t_ns);
  if (scene_->ego_poses.size() < 2) return e;
  const int64_t lo = scene_->ego_poses.front().timestamp_us * 1000;
  const int64_t hi = scene_->ego_poses.back().timestamp_us * 1000;
  const int64_t h = static_cast<int64_t>(std::llround(options_.diff_half_window_s * 1e9));
  // Velocity and yaw rate at time t by central differences, one-sided at the ends.
  auto velocity = [&](int64_t t, double* yaw_rate) {
    const int64_t a = std::max(t - h, lo), b = std::min(t + h, hi);
    if (b <= a) {
      if (yaw_rate) *yaw_rate = 0.0;
      return Eigen::Vector2d(0.0, 0.0);
    }
    const Pose3 pa = scene_->EgoPoseAt(a), pb = scene_->EgoPoseAt(b);
    const double dt = 1e-9 * static_cast<double>(b - a);
    if (yaw_rate) *yaw_rate = WrapAngle(YawOf(pb.rotation) - YawOf(pa.rotation)) / dt;
    return Eigen::Vector2d((pb.translation - pa.translation).head<2>() / dt);
  };
  const Eigen::Vector2d v = velocity(t_ns, &e.yaw_rate_rps);
  e.vx_mps = v.x();
  e.vy_mps = v.y();
  const int64_t a = std::max(t_ns - h, lo), b = std::min(t_ns + h, hi);
  if (b > a) {
    const Eigen::Vector2d acc = (velocity(b, nullptr) - velocity(a, nullptr)) / (1e-9 * (b - a));
    e.ax_mps2 = acc.x();
    e.ay_mps2 = acc.y();
  }
  return e;
}

}  // namespace mapunc::drive
