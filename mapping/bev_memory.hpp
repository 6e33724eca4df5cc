// The BEV remembered over frames. The ground does not move, so earlier
// frames still show it: where a car or its smear hides the ground now, where
// the cameras see a place more coarsely now than before (a line far ahead a
// second ago is close now; behind the ego it was seen by the finer front
// camera), and where no camera sees it now (under the ego, beyond the rear
// camera's reach).
//
// The memory is kept on a grid fixed to the ground (global axes, the BEV's
// cell size), not in the ego frame: warping an ego-frame memory every frame
// would resample it every frame, and the repeated interpolation blurs thin
// lines (measured: a solid centre line lost a third of its contrast). Here an
// observation is resampled once into the ground grid and once back into the
// ego grid it is used in; the grid moves with the ego in whole cells.
//
// Each cell blends its views by weight 1 / GSD^2 (the finer view dominates).
// The remembered weight decays by `decay` per 0.1 s, so a moved car or a
// changed view fades within a few frames. Where a camera sees the cell now,
// the memory counts `seen_weight` times less: lane paint is found by its dash
// pattern in the current view, which a long memory blurs (docs/mapper.md has
// the measurements), while hidden and unseen ground
// keeps the long memory (crossings, boundaries). A cell whose weight falls below that
// of one view at the coarsest usable GSD is forgotten. After a gap of more
// than a second, or a jump of the ego pose, the memory starts over.
#pragma once

#include <cstdint>
#include <opencv2/core.hpp>

#include "common/geometry.hpp"
#include "mapping/bev_image.hpp"
#include "mapping/ground_lookup.hpp"

namespace mapunc::mapping {

class BevMemory {
 public:
  BevMemory(double decay_per_100ms, double seen_weight, double max_gsd_m)
      : decay_(decay_per_100ms),
        seen_weight_(static_cast<float>(seen_weight)),
        max_gsd_m_(max_gsd_m) {}

  /// Fuses `current` (sampled through `lookup`, ego frame at `ego_pose`, at
  /// `stamp_ns`) with the memory, adds it to the memory and returns the fused
  /// BEV; cells seen only in the memory are observed with camera -1.
  BevImage Fuse(const BevImage& current, const GroundLookup& lookup, const Pose2& ego_pose,
                int64_t stamp_ns);
  void Reset() { has_memory_ = false; }
  /// The remembered ground as seen from `ego_pose` at `stamp_ns` (grey level,
  /// and 255 where known), without changing the memory; false when there is
  /// no memory to use then (as Fuse would start over).
  bool Recall(const BevGrid& grid, const Pose2& ego_pose, int64_t stamp_ns, cv::Mat* gray,
              cv::Mat* known) const;

 private:
  // Places the ground grid so that it covers the ego's range around `ego`
  // (moving the remembered cells by whole cells), or starts it empty.
  void Follow(const BevGrid& grid, const Pose2& ego, bool keep);
  // Whether the memory still lines up with the ground at this pose and time.
  bool Usable(const BevGrid& grid, const Pose2& ego_pose, int64_t stamp_ns) const;
  // The memory's weights and weighted sums warped into the ego grid at `ego_pose`.
  void Warped(const BevGrid& grid, const Pose2& ego_pose, cv::Mat* weight, cv::Mat* sum) const;

  double decay_;
  float seen_weight_;
  double max_gsd_m_;
  bool has_memory_ = false;
  int64_t stamp_ns_ = 0;
  Pose2 pose_;
  double cell_m_ = 0.0;
  int64_t origin_col_ = 0, origin_row_ = 0;  // global cell index of the grid's (0, 0)
  // Per ground cell (CV_32F): the views' summed weights (decayed) and their
  // weighted brightness sum; the blended brightness is their ratio. Kept as
  // sums, a warp interpolates both and their ratio weighs each cell by its
  // weight, and decay and fusion are plain additions and scalings.
  cv::Mat weight_, sum_;
};

}  // namespace mapunc::mapping
