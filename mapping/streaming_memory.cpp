#include "mapping/streaming_memory.hpp"

#include <algorithm>
#include <cmath>

namespace mapunc::mapping {
namespace {

// Closest point on a polyline (closed: wraps) with its interpolated covariance.
struct Projection {
  Eigen::Vector2d point;
  Eigen::Matrix2d cov;
  double distance = 1e9;
};

Projection Project(const VectorElement& e, const Eigen::Vector2d& p) {
  Projection best;
  const auto& v = e.element.vertices;
  const size_t n = v.size();
  const size_t segs = e.element.closed ? n : (n > 0 ? n - 1 : 0);
  if (n == 1) {
    best.point = {v[0].x, v[0].y};
    best.cov = e.cov[0];
    best.distance = (best.point - p).norm();
  }
  for (size_t i = 0; i < segs; ++i) {
    const size_t j = (i + 1) % n;
    const Eigen::Vector2d a(v[i].x, v[i].y), b(v[j].x, v[j].y);
    const Eigen::Vector2d ab = b - a;
    const double l2 = ab.squaredNorm();
    const double t = l2 > 0 ? std::clamp((p - a).dot(ab) / l2, 0.0, 1.0) : 0.0;
    const Eigen::Vector2d q = a + t * ab;
    const double d = (q - p).norm();
    if (d < best.distance) {
      best.distance = d;
      best.point = q;
      best.cov = (1.0 - t) * e.cov[i] + t * e.cov[j];
    }
  }
  return best;
}

bool InsideRange(const VectorElement& e, double rx, double ry) {
  for (const auto& v : e.element.vertices)
    if (std::abs(v.x) > rx / 2.0 + 0.5 || std::abs(v.y) > ry / 2.0 + 0.5) return false;
  return true;
}

}  // namespace

VectorElement TransformElement(const VectorElement& e, const Pose2& tf) {
  VectorElement out = e;
  const double c = std::cos(tf.yaw), s = std::sin(tf.yaw);
  Eigen::Matrix2d r;
  r << c, -s, s, c;
  for (size_t i = 0; i < e.element.vertices.size(); ++i) {
    const auto& v = e.element.vertices[i];
    const Eigen::Vector2d p = tf.ToParent({v.x, v.y});
    out.element.vertices[i].x = p.x();
    out.element.vertices[i].y = p.y();
    out.cov[i] = r * e.cov[i] * r.transpose();
  }
  return out;
}

StreamingMemory::StreamingMemory(const StreamingOptions& streaming,
                                 const UncertaintyOptions& uncertainty, double range_x_m,
                                 double range_y_m)
    : opt_(streaming), unc_(uncertainty), range_x_m_(range_x_m), range_y_m_(range_y_m) {}

void StreamingMemory::Reset() { memory_.clear(); }

std::vector<VectorElement> StreamingMemory::Fuse(std::vector<VectorElement> current,
                                                 const Pose2& ego_pose) {
  if (!opt_.enabled) {
    for (auto& e : current) e.element.id = next_id_++;
    return current;
  }
  // Warp the memory into the current ego frame and add process noise.
  const Pose2 to_ego = ego_pose.Inverse();
  std::vector<VectorElement> warped;
  warped.reserve(memory_.size());
  const double pn = 2.0 * opt_.process_noise_m * opt_.process_noise_m;
  for (const auto& m : memory_) {
    VectorElement w = TransformElement(m.global, to_ego);
    for (auto& c : w.cov) c += pn * Eigen::Matrix2d::Identity();
    warped.push_back(std::move(w));
  }
  std::vector<char> used(memory_.size(), 0);
  std::vector<Remembered> next;
  std::sort(current.begin(), current.end(), [](const VectorElement& a, const VectorElement& b) {
    return a.element.score > b.element.score;
  });
  const double inflate = 1.0 / std::max(1e-3, 1.0 - opt_.correlation);
  for (auto& cur : current) {
    const MapClass label = cur.element.Label();
    int best = -1;
    double best_d = opt_.match_distance_m;
    for (size_t k = 0; k < warped.size(); ++k) {
      if (used[k] || warped[k].element.Label() != label ||
          warped[k].element.closed != cur.element.closed)
        continue;
      double sum = 0;
      int close = 0;
      for (const auto& v : cur.element.vertices) {
        const double d = Project(warped[k], {v.x, v.y}).distance;
        if (d < opt_.match_distance_m) sum += d, ++close;
      }
      if (close < static_cast<int>(cur.element.vertices.size()) / 2) continue;
      const double mean = sum / close;
      if (mean < best_d) best_d = mean, best = static_cast<int>(k);
    }
    int observations = 1;
    if (best >= 0) {
      used[best] = 1;
      const VectorElement& mem = warped[best];
      const size_t n = cur.element.vertices.size();
      for (size_t i = 0; i < n; ++i) {
        auto& v = cur.element.vertices[i];
        const Projection pr = Project(mem, {v.x, v.y});
        if (pr.distance >= opt_.match_distance_m) continue;
        const size_t a = cur.element.closed ? (i + n - 1) % n : (i > 0 ? i - 1 : 0);
        const size_t b = cur.element.closed ? (i + 1) % n : std::min(n - 1, i + 1);
        Eigen::Vector2d t(cur.element.vertices[b].x - cur.element.vertices[a].x,
                          cur.element.vertices[b].y - cur.element.vertices[a].y);
        if (t.norm() < 1e-9) continue;
        t.normalize();
        const Eigen::Vector2d nrm(-t.y(), t.x());
        const double vc = nrm.dot(cur.cov[i] * nrm);
        const double vm = inflate * nrm.dot(pr.cov * nrm);
        if (vc <= 0 || vm <= 0) continue;
        const double delta = (pr.point - Eigen::Vector2d(v.x, v.y)).dot(nrm);
        const double vf = vc * vm / (vc + vm);
        const Eigen::Vector2d moved = Eigen::Vector2d(v.x, v.y) + delta * vc / (vc + vm) * nrm;
        v.x = moved.x();
        v.y = moved.y();
        // Shrink the normal spread only: S Sigma S with S = I + (f - 1) n n^T stays PSD.
        const double f = std::sqrt(vf / vc);
        const Eigen::Matrix2d s = Eigen::Matrix2d::Identity() + (f - 1.0) * nrm * nrm.transpose();
        cur.cov[i] = s * cur.cov[i] * s;
      }
      UpdateScales(&cur, unc_);
      for (int c = 0; c < kNumMapClasses; ++c)
        cur.element.class_probs[c] =
            0.5 * (cur.element.class_probs[c] + mem.element.class_probs[c]);
      cur.element.score = std::max(cur.element.score, 0.9 * mem.element.score);
      cur.element.id = mem.element.id;
      observations = memory_[best].observations + 1;
    } else {
      cur.element.id = next_id_++;
    }
    next.push_back({TransformElement(cur, ego_pose), 0, observations});
  }
  // Confirmation by repetition ranks what stays in place above what was seen once (the
  // remembered score is left as it was measured).
  std::vector<VectorElement> out = current;
  const double confirm = opt_.confirm_frames + 0.5;
  for (size_t i = 0; i < current.size(); ++i)
    out[i].element.score *= std::min(1.0, (next[i].observations + 0.5) / confirm);
  // Carry remembered elements not seen now, while they are young and in range.
  for (size_t k = 0; k < warped.size(); ++k) {
    if (used[k]) continue;
    Remembered m = memory_[k];
    m.unseen += 1;
    if (m.unseen > opt_.max_unseen_frames || !InsideRange(warped[k], range_x_m_, range_y_m_))
      continue;
    VectorElement w = warped[k];
    w.element.score *= 0.7;
    UpdateScales(&w, unc_);
    m.global = TransformElement(w, ego_pose);
    next.push_back(m);
    out.push_back(std::move(w));
  }
  memory_ = std::move(next);
  return out;
}

}  // namespace mapunc::mapping
