#include "mapping/exposure_gains.hpp"

#include <gtest/gtest.h>

#include "mapping/ground_renderer.hpp"
#include "tests/support/shipped_config.hpp"

namespace mapunc::mapping {
namespace {

using mapunc::testing::ShippedMapperOptions;

TEST(ExposureGains, TheNuScenesRigsOverlapsNearTheRigGiveEveryCameraItsGain) {
  // The shipped grid and rig; every camera sees the same ground at 80 grey levels, the
  // front-left one (index 1) exposed 1.5x brighter.
  const MapperOptions o = ShippedMapperOptions();
  const BevGrid grid = BevGrid::Make(o.range_x_m, o.range_y_m, o.bev.cell_size_m);
  const GroundLookup lookup(NuScenesRig(), grid, o.bev, o.uncertainty);
  std::vector<cv::Mat> images;
  for (int i = 0; i < static_cast<int>(lookup.rig().size()); ++i)
    images.emplace_back(lookup.Height(i), lookup.Width(i), CV_8UC1, cv::Scalar(i == 1 ? 120 : 80));
  const ExposureGains g =
      EstimateExposureGains(lookup, images, o.bev.exposure_tolerance, o.bev.max_exposure_gain);
  // Before, the overlaps were sampled too sparsely for any pair to count: no gain at all.
  EXPECT_GE(g.pairs_used, 4);
  ASSERT_EQ(g.gain.size(), images.size());
  EXPECT_NEAR(g.gain[1] * 120.0 / (g.gain[0] * 80.0), 1.0, 0.03);
  EXPECT_NEAR(g.gain[0], g.gain[2], 0.03);
  // A rig already at one exposure is left alone.
  images[1].setTo(cv::Scalar(80));
  const ExposureGains same =
      EstimateExposureGains(lookup, images, o.bev.exposure_tolerance, o.bev.max_exposure_gain);
  for (double v : same.gain) EXPECT_EQ(v, 1.0);
}

}  // namespace
}  // namespace mapunc::mapping
