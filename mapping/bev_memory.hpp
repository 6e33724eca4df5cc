// The BEV remembered over frames. The ground does not move, so the previous
// frames' BEV, warped by the ego motion into the current frame, still shows
// it: where a car or its smear hides the ground now, where the cameras see a
// place more coarsely now than before (a line far ahead a second ago is close
// now; behind the ego it was seen by the finer front camera), and where no
// camera sees it now (under the ego, beyond the rear camera's reach). Each
// cell blends its views by weight 1 / GSD^2 (the finer view dominates); the
// remembered weight decays per frame, so a moved car or a changed view fades
// within a few frames, and a cell whose remembered weight falls below that of
// one view at the coarsest usable GSD is forgotten. The decay is given per
// 0.1 s (one map at 10 Hz); after a gap of more than a second, or a jump of
// the ego pose, the memory starts over.
#pragma once

#include <cstdint>
#include <opencv2/core.hpp>

#include "common/geometry.hpp"
#include "mapping/bev_image.hpp"
#include "mapping/ground_lookup.hpp"
#include "mapping/mapper_options.hpp"

namespace mapunc::mapping {

class BevMemory {
 public:
  BevMemory(double decay_per_100ms, double max_gsd_m)
      : decay_(decay_per_100ms), max_gsd_m_(max_gsd_m) {}

  /// Fuses `current` (sampled through `lookup`, ego frame at `ego_pose`, at
  /// `stamp_ns`) with the memory and returns the fused BEV; cells seen only in
  /// the memory are observed with camera -1.
  BevImage Fuse(const BevImage& current, const GroundLookup& lookup, const Pose2& ego_pose,
                int64_t stamp_ns);
  void Reset() { has_memory_ = false; }

 private:
  double decay_, max_gsd_m_;
  bool has_memory_ = false;
  Pose2 pose_;
  int64_t stamp_ns_ = 0;
  cv::Mat gray_;    // CV_32F, fused brightness
  cv::Mat weight_;  // CV_32F, sum of the views' weights (1 / GSD^2, decayed)
};

}  // namespace mapunc::mapping
