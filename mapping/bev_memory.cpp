#include "mapping/bev_memory.hpp"

#include <cmath>
#include <opencv2/imgproc.hpp>

namespace mapunc::mapping {
namespace {

// The affine map from a cell's (col, row) in the current grid to the same
// ground point's (col, row) in the previous frame's grid (pixel centres at
// integers, as cv::warpAffine samples).
cv::Mat CurrentToPrevious(const BevGrid& grid, const Pose2& current, const Pose2& previous) {
  const Pose2 rel = previous.Inverse().Compose(current);  // current ego -> previous ego
  cv::Point2f from[3], to[3];
  const int rc[3][2] = {{0, 0}, {0, grid.cols - 1}, {grid.rows - 1, 0}};
  for (int k = 0; k < 3; ++k) {
    const int r = rc[k][0], c = rc[k][1];
    const Eigen::Vector2d g = grid.ToGrid(rel.ToParent(grid.CellCentre(r, c)));
    from[k] = cv::Point2f(static_cast<float>(c), static_cast<float>(r));
    to[k] = cv::Point2f(static_cast<float>(g.y() - 0.5), static_cast<float>(g.x() - 0.5));
  }
  return cv::getAffineTransform(from, to);
}

// Beyond these the remembered BEV is not trusted to line up with the ground:
// a replay that jumped, or the ego pose re-initialised.
constexpr double kMaxGapS = 1.0;
constexpr double kMaxSpeedMps = 40.0;

}  // namespace

BevImage BevMemory::Fuse(const BevImage& current, const GroundLookup& lookup, const Pose2& ego_pose,
                         int64_t stamp_ns) {
  const BevGrid& grid = lookup.grid();
  const cv::Size size(grid.cols, grid.rows);
  const double dt_s = 1e-9 * static_cast<double>(stamp_ns - stamp_ns_);
  const bool usable =
      has_memory_ && gray_.size() == size && dt_s > 0.0 && dt_s <= kMaxGapS &&
      std::hypot(ego_pose.x - pose_.x, ego_pose.y - pose_.y) <= 1.0 + kMaxSpeedMps * dt_s;
  cv::Mat gray, weight;
  if (usable) {
    const cv::Mat m = CurrentToPrevious(grid, ego_pose, pose_);
    cv::warpAffine(gray_, gray, m, size, cv::INTER_LINEAR | cv::WARP_INVERSE_MAP,
                   cv::BORDER_CONSTANT, 0.0);
    cv::warpAffine(weight_, weight, m, size, cv::INTER_LINEAR | cv::WARP_INVERSE_MAP,
                   cv::BORDER_CONSTANT, 0.0);
    weight *= std::pow(decay_, dt_s / 0.1);
  } else {
    gray = cv::Mat(size, CV_32F, cv::Scalar(0));
    weight = cv::Mat(size, CV_32F, cv::Scalar(0));
  }
  const float forget = static_cast<float>(1.0 / (max_gsd_m_ * max_gsd_m_));
  BevImage out;
  out.gray = cv::Mat(size, CV_8UC1, cv::Scalar(0));
  out.observed = cv::Mat(size, CV_8UC1, cv::Scalar(0));
  out.camera = cv::Mat(size, CV_8SC1, cv::Scalar(-1));
  const auto& cells = lookup.cells();
  float* mg = gray.ptr<float>();
  float* mw = weight.ptr<float>();
  int seen = 0;
  for (int i = 0; i < grid.size(); ++i) {
    if (mw[i] < forget) mw[i] = 0.0f;
    if (current.observed.data[i]) {
      const float gsd = std::max(cells[i].gsd_m, 1e-3f);
      const float w = 1.0f / (gsd * gsd);
      mg[i] = (mw[i] * mg[i] + w * current.gray.data[i]) / (mw[i] + w);
      mw[i] += w;
      out.camera.ptr<int8_t>()[i] = current.camera.ptr<int8_t>()[i];
    } else if (mw[i] <= 0.0f) {
      continue;
    }
    out.gray.data[i] = cv::saturate_cast<uint8_t>(mg[i]);
    out.observed.data[i] = 255;
    ++seen;
  }
  out.observed_fraction = grid.size() > 0 ? static_cast<double>(seen) / grid.size() : 0.0;
  gray_ = gray;
  weight_ = weight;
  pose_ = ego_pose;
  stamp_ns_ = stamp_ns;
  has_memory_ = true;
  return out;
}

}  // namespace mapunc::mapping
