// Per-camera photometric alignment. Cameras of a rig expose and white-balance
// on their own, so the same asphalt comes out brighter in one camera than in
// its neighbour; stitched into one BEV, the step between their views looks
// like a road edge and shifts every brightness threshold. Where two cameras
// see the same ground cell (their overlaps), the ratio of their median
// brightness is the ratio of their exposures (the median is robust to what
// stands above the ground, which each camera smears differently). The gains
// are the least-squares solution of log g_a - log g_b = log(m_b / m_a) over
// the overlapping pairs, with the mean log gain 0 (the rig's mean exposure is
// kept).
#pragma once

#include <opencv2/core.hpp>
#include <vector>

#include "mapping/ground_lookup.hpp"

namespace mapunc::mapping {

struct ExposureGains {
  std::vector<double> gain;  // per rig camera; 1 for cameras without overlap evidence
  int pairs_used = 0;        // camera pairs with enough overlap samples
};

/// Gains that bring the working-scale gray `images` (index = rig camera, empty
/// = missing) to one exposure. Gains within `tolerance` (relative) of 1 for
/// every camera are returned as exactly 1 (nothing to correct); each gain is
/// clamped to [1 / max_gain, max_gain].
ExposureGains EstimateExposureGains(const GroundLookup& lookup, const std::vector<cv::Mat>& images,
                                    double tolerance, double max_gain);

}  // namespace mapunc::mapping
