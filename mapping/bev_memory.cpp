#include "mapping/bev_memory.hpp"

#include <cmath>
#include <opencv2/imgproc.hpp>

namespace mapunc::mapping {
namespace {

// Beyond these the remembered BEV is not trusted to line up with the ground:
// a replay that jumped, or the ego pose re-initialised.
constexpr double kMaxGapS = 1.0;
constexpr double kMaxSpeedMps = 40.0;
// The ground grid reaches this far beyond the range's corners around the
// ego; it is moved when the ego has gone this far from its centre.
constexpr double kMarginM = 5.0;

// The affine map from an ego-grid cell's (col, row) to the ground-grid
// (col, row) of the same point (pixel centres at integers, as cv::warpAffine
// samples).
cv::Mat EgoToGround(const BevGrid& grid, const Pose2& ego, double cell_m, int64_t origin_col,
                    int64_t origin_row) {
  cv::Point2f from[3], to[3];
  const int rc[3][2] = {{0, 0}, {0, grid.cols - 1}, {grid.rows - 1, 0}};
  for (int k = 0; k < 3; ++k) {
    const int r = rc[k][0], c = rc[k][1];
    const Eigen::Vector2d g = ego.ToParent(grid.CellCentre(r, c));
    from[k] = cv::Point2f(static_cast<float>(c), static_cast<float>(r));
    to[k] = cv::Point2f(static_cast<float>(g.x() / cell_m - 0.5 - origin_col),
                        static_cast<float>(g.y() / cell_m - 0.5 - origin_row));
  }
  return cv::getAffineTransform(from, to);
}

}  // namespace

void BevMemory::Follow(const BevGrid& grid, const Pose2& ego, bool keep) {
  cell_m_ = grid.cell_m;
  const double half = 0.5 * std::hypot(grid.range_x_m, grid.range_y_m) + 2.0 * kMarginM;
  const int n = static_cast<int>(std::ceil(2.0 * half / cell_m_));
  const int64_t want_col = static_cast<int64_t>(std::floor(ego.x / cell_m_)) - n / 2;
  const int64_t want_row = static_cast<int64_t>(std::floor(ego.y / cell_m_)) - n / 2;
  const int64_t reach = static_cast<int64_t>(kMarginM / cell_m_);
  if (keep && weight_.rows == n && std::abs(want_col - origin_col_) <= reach &&
      std::abs(want_row - origin_row_) <= reach)
    return;
  cv::Mat weight(n, n, CV_32F, cv::Scalar(0)), sum(n, n, CV_32F, cv::Scalar(0));
  if (keep && weight_.rows == n) {
    // Whole cells: the remembered values move without being resampled.
    const int dc = static_cast<int>(want_col - origin_col_),
              dr = static_cast<int>(want_row - origin_row_);
    const int c0 = std::max(0, dc), r0 = std::max(0, dr);
    const int c1 = std::min(n, n + dc), r1 = std::min(n, n + dr);
    if (c1 > c0 && r1 > r0) {
      const cv::Rect src(c0, r0, c1 - c0, r1 - r0), dst(c0 - dc, r0 - dr, c1 - c0, r1 - r0);
      weight_(src).copyTo(weight(dst));
      sum_(src).copyTo(sum(dst));
    }
  }
  weight_ = weight;
  sum_ = sum;
  origin_col_ = want_col;
  origin_row_ = want_row;
}

bool BevMemory::Usable(const BevGrid& grid, const Pose2& ego_pose, int64_t stamp_ns) const {
  const double dt_s = 1e-9 * static_cast<double>(stamp_ns - stamp_ns_);
  return has_memory_ && cell_m_ == grid.cell_m && dt_s > 0.0 && dt_s <= kMaxGapS &&
         std::hypot(ego_pose.x - pose_.x, ego_pose.y - pose_.y) <= 1.0 + kMaxSpeedMps * dt_s;
}

void BevMemory::Warped(const BevGrid& grid, const Pose2& ego_pose, cv::Mat* weight,
                       cv::Mat* sum) const {
  const cv::Size size(grid.cols, grid.rows);
  const cv::Mat to_ground = EgoToGround(grid, ego_pose, cell_m_, origin_col_, origin_row_);
  cv::warpAffine(weight_, *weight, to_ground, size, cv::INTER_LINEAR | cv::WARP_INVERSE_MAP,
                 cv::BORDER_CONSTANT, 0.0);
  cv::warpAffine(sum_, *sum, to_ground, size, cv::INTER_LINEAR | cv::WARP_INVERSE_MAP,
                 cv::BORDER_CONSTANT, 0.0);
}

bool BevMemory::Recall(const BevGrid& grid, const Pose2& ego_pose, int64_t stamp_ns, cv::Mat* gray,
                       cv::Mat* known) const {
  if (!Usable(grid, ego_pose, stamp_ns)) return false;
  cv::Mat weight, sum;
  Warped(grid, ego_pose, &weight, &sum);
  const float enough = static_cast<float>(0.5 / (max_gsd_m_ * max_gsd_m_));  // as Fuse counts
  *gray = cv::Mat(grid.rows, grid.cols, CV_8UC1, cv::Scalar(0));
  *known = cv::Mat(grid.rows, grid.cols, CV_8UC1, cv::Scalar(0));
  const float* w = weight.ptr<float>();
  const float* s = sum.ptr<float>();
  for (int i = 0; i < grid.size(); ++i) {
    if (w[i] <= enough) continue;
    gray->data[i] = cv::saturate_cast<uint8_t>(s[i] / w[i]);
    known->data[i] = 255;
  }
  return true;
}

BevImage BevMemory::Fuse(const BevImage& current, const GroundLookup& lookup, const Pose2& ego_pose,
                         int64_t stamp_ns) {
  const BevGrid& grid = lookup.grid();
  const cv::Size size(grid.cols, grid.rows);
  const double dt_s = 1e-9 * static_cast<double>(stamp_ns - stamp_ns_);
  const bool usable = Usable(grid, ego_pose, stamp_ns);
  Follow(grid, ego_pose, usable);
  // Decay, and forget a cell whose weight fell below that of one view at the
  // coarsest usable GSD.
  const float decay = usable ? static_cast<float>(std::pow(decay_, dt_s / 0.1)) : 1.0f;
  const float forget = static_cast<float>(1.0 / (max_gsd_m_ * max_gsd_m_));
  float* w = weight_.ptr<float>();
  float* s = sum_.ptr<float>();
  for (size_t i = 0, n = weight_.total(); i < n; ++i) {
    const float keep_cell = w[i] * decay >= forget ? decay : 0.0f;
    w[i] *= keep_cell;
    s[i] *= keep_cell;
  }

  // The memory, as seen from the ego now (each past view resampled once more).
  const cv::Mat to_ground = EgoToGround(grid, ego_pose, cell_m_, origin_col_, origin_row_);
  cv::Mat mem_weight, mem_sum;
  Warped(grid, ego_pose, &mem_weight, &mem_sum);

  BevImage out;
  out.gray = cv::Mat(size, CV_8UC1, cv::Scalar(0));
  out.observed = cv::Mat(size, CV_8UC1, cv::Scalar(0));
  out.camera = cv::Mat(size, CV_8SC1, cv::Scalar(-1));
  // This view's weight and weighted brightness per cell.
  cv::Mat now_weight(size, CV_32F, cv::Scalar(0)), now_sum(size, CV_32F, cv::Scalar(0));
  const auto& cells = lookup.cells();
  const float* mw = mem_weight.ptr<float>();
  const float* ms = mem_sum.ptr<float>();
  float* nw = now_weight.ptr<float>();
  float* ns = now_sum.ptr<float>();
  int seen = 0;
  for (int i = 0; i < grid.size(); ++i) {
    // At the memory's edge the warp mixes remembered and empty cells: a cell
    // counts while half of one coarsest view's weight is there.
    const bool known = mw[i] > 0.5f * forget;
    float w_mem = known ? mw[i] : 0.0f;
    float s_mem = known ? ms[i] : 0.0f;
    float value = known ? s_mem / w_mem : 0.0f;
    if (current.observed.data[i]) {
      const float gsd = std::max(cells[i].gsd_m, 1e-3f);
      nw[i] = 1.0f / (gsd * gsd);
      ns[i] = nw[i] * current.gray.data[i];
      w_mem *= seen_weight_;
      s_mem *= seen_weight_;
      value = (s_mem + ns[i]) / (w_mem + nw[i]);
      out.camera.ptr<int8_t>()[i] = current.camera.ptr<int8_t>()[i];
    } else if (w_mem <= 0.0f) {
      continue;
    }
    out.gray.data[i] = cv::saturate_cast<uint8_t>(value);
    out.observed.data[i] = 255;
    ++seen;
  }
  out.observed_fraction = grid.size() > 0 ? static_cast<double>(seen) / grid.size() : 0.0;

  // The current view joins the memory (resampled once, into the ground grid).
  // Only the ground cells under the ego grid can receive anything.
  cv::Mat to_ego;
  cv::invertAffineTransform(to_ground, to_ego);
  // (A bilinear warp reads up to one cell beyond the ego grid's outer cells.)
  std::vector<cv::Point2f> corners{{-1.0f, -1.0f},
                                   {static_cast<float>(grid.cols), -1.0f},
                                   {-1.0f, static_cast<float>(grid.rows)},
                                   {static_cast<float>(grid.cols), static_cast<float>(grid.rows)}};
  cv::transform(corners, corners, to_ground);
  cv::Rect under = cv::boundingRect(corners);
  under = cv::Rect(under.x - 1, under.y - 1, under.width + 2, under.height + 2) &
          cv::Rect(0, 0, weight_.cols, weight_.rows);
  if (!under.empty()) {
    // The same map, into the sub-grid's own (col, row).
    cv::Mat to_ego_under = to_ego.clone();
    to_ego_under.at<double>(0, 2) +=
        to_ego.at<double>(0, 0) * under.x + to_ego.at<double>(0, 1) * under.y;
    to_ego_under.at<double>(1, 2) +=
        to_ego.at<double>(1, 0) * under.x + to_ego.at<double>(1, 1) * under.y;
    cv::Mat add_weight, add_sum;
    cv::warpAffine(now_weight, add_weight, to_ego_under, under.size(),
                   cv::INTER_LINEAR | cv::WARP_INVERSE_MAP, cv::BORDER_CONSTANT, 0.0);
    cv::warpAffine(now_sum, add_sum, to_ego_under, under.size(),
                   cv::INTER_LINEAR | cv::WARP_INVERSE_MAP, cv::BORDER_CONSTANT, 0.0);
    weight_(under) += add_weight;
    sum_(under) += add_sum;
  }

  pose_ = ego_pose;
  stamp_ns_ = stamp_ns;
  has_memory_ = true;
  return out;
}

}  // namespace mapunc::mapping
