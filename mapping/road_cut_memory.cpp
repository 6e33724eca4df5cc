#include "mapping/road_cut_memory.hpp"

#include <cmath>

namespace mapunc::mapping {
namespace {

// A cut applies to the lines of one road: found cuts further apart across the
// road than this, or turned by more than this, are different cuts.
constexpr double kSameRoadLateralM = 20.0;
constexpr double kSameRoadCos = 0.94;  // 20 deg
// The position follows the mean of the last few findings (the ego moves, the
// view of the place improves).
constexpr double kMaxWeight = 8.0;

Eigen::Vector2d Rotate(const Eigen::Vector2d& v, double yaw) {
  const double c = std::cos(yaw), s = std::sin(yaw);
  return {c * v.x() - s * v.y(), s * v.x() + c * v.y()};
}

}  // namespace

RoadCutMemory::RoadCutMemory(const StreamingOptions& o, double range_x_m, double range_y_m)
    : decay_(o.piece_cut_decay),
      min_evidence_(o.piece_cut_min_evidence),
      match_m_(o.piece_cut_match_m),
      half_x_(0.5 * range_x_m),
      half_y_(0.5 * range_y_m) {}

std::vector<RoadCut> RoadCutMemory::Update(const std::vector<RoadCut>& found,
                                           const Pose2& ego_pose) {
  // Cuts that left the range are forgotten (the drive does not come back);
  // the others lose evidence for this frame, found again or not.
  std::vector<Remembered> kept;
  kept.reserve(cuts_.size() + found.size());
  for (Remembered& r : cuts_) {
    const Eigen::Vector2d q = ego_pose.FromParent(r.point);
    if (std::abs(q.x()) > half_x_ || std::abs(q.y()) > half_y_) continue;
    r.evidence *= decay_;
    kept.push_back(r);
  }
  cuts_ = std::move(kept);
  const size_t remembered = cuts_.size();
  std::vector<char> matched(remembered, 0);
  for (const RoadCut& f : found) {
    const Eigen::Vector2d p = ego_pose.ToParent(f.point);
    Eigen::Vector2d d = Rotate(f.dir, ego_pose.yaw).normalized();
    int best = -1;
    double best_along = match_m_;
    for (size_t i = 0; i < remembered; ++i) {
      const Remembered& r = cuts_[i];
      if (matched[i] || std::abs(r.dir.dot(d)) < kSameRoadCos) continue;
      const Eigen::Vector2d delta = p - r.point;
      const Eigen::Vector2d n(-r.dir.y(), r.dir.x());
      const double along = std::abs(delta.dot(r.dir));
      if (along < best_along && std::abs(delta.dot(n)) < kSameRoadLateralM)
        best = static_cast<int>(i), best_along = along;
    }
    if (best < 0) {
      cuts_.push_back({p, d, 1.0, 1.0});
      continue;
    }
    Remembered& r = cuts_[best];
    matched[best] = 1;
    if (d.dot(r.dir) < 0) d = -d;
    const double w = r.weight;
    r.point = (w * r.point + p) / (w + 1.0);
    r.dir = (w * r.dir + d).normalized();
    r.weight = std::min(kMaxWeight, w + 1.0);
    r.evidence += 1.0;
  }
  std::vector<RoadCut> out;
  const Pose2 to_ego = ego_pose.Inverse();
  for (const Remembered& r : cuts_)
    if (r.evidence >= min_evidence_)
      out.push_back({ego_pose.FromParent(r.point), Rotate(r.dir, to_ego.yaw)});
  return out;
}

}  // namespace mapunc::mapping
