#include "mapping/object_mask.hpp"

#include <gtest/gtest.h>

#include "common/nuscenes_rig.hpp"
#include "mapping/bev_image.hpp"
#include "tests/support/shipped_config.hpp"

namespace mapunc::mapping {
namespace {

using mapunc::testing::ShippedMapperOptions;

struct Rig {
  MapperOptions opt = ShippedMapperOptions();
  BevGrid grid = BevGrid::Make(60.0, 30.0, 0.15);
  GroundLookup lookup{NuScenesRig(), grid, opt.bev, opt.uncertainty};
  ObjectMaskOptions mask;
  Rig() {
    mask.margin_m = 0.3;
    mask.reach_m = 45.0;
  }
};

AgentState Car(double x, double y, double yaw = 0.0) {
  AgentState a;
  a.x_m = x;
  a.y_m = y;
  a.yaw_rad = yaw;
  a.length_m = 4.5;
  a.width_m = 1.9;
  a.height_m = 1.6;
  return a;
}

int Channel(const std::string& name) {
  const auto rig = NuScenesRig();
  for (size_t i = 0; i < rig.size(); ++i)
    if (rig[i].channel == name) return static_cast<int>(i);
  return -1;
}

// The working-scale pixel at which camera `cam` sees the ego-frame point p.
cv::Point PixelOf(const Rig& r, int cam, const Eigen::Vector3d& p) {
  const auto px = r.lookup.rig()[cam].Project(p, 0.1);
  EXPECT_TRUE(px.has_value());
  return {static_cast<int>(px->x() / r.lookup.reduction()),
          static_cast<int>(px->y() / r.lookup.reduction())};
}

TEST(ObjectMask, ACarAheadMasksItsFootprintAndWhatStandsAboveItInTheFrontCamera) {
  Rig r;
  // The ego at (100, 50) heading +y in the global frame; the car 12 m ahead of it.
  const Pose2 ego{100.0, 50.0, kPi / 2};
  const AgentState car = Car(100.0, 62.0, kPi / 2);
  int masked = 0;
  const auto masks = ObjectMasks(r.lookup, {car}, ego, r.mask, &masked);
  EXPECT_EQ(masked, 1);
  const int front = Channel("CAM_FRONT"), back = Channel("CAM_BACK");
  ASSERT_FALSE(masks[front].empty());
  // Its ground centre, its roof and the ground beside it (2 m outside the box).
  EXPECT_EQ(masks[front].at<uint8_t>(PixelOf(r, front, {12.0, 0.0, 0.0})), 255);
  EXPECT_EQ(masks[front].at<uint8_t>(PixelOf(r, front, {12.0, 0.0, 1.5})), 255);
  EXPECT_EQ(masks[front].at<uint8_t>(PixelOf(r, front, {12.0, 3.0, 0.0})), 0);
  EXPECT_EQ(masks[front].at<uint8_t>(PixelOf(r, front, {8.0, 0.0, 0.0})), 0);  // before it
  // The rear camera does not see it.
  EXPECT_TRUE(masks[back].empty() || cv::countNonZero(masks[back]) == 0);
}

TEST(ObjectMask, ABoxBesideTheRigReachingBehindACameraStillMasksWhatTheCameraSees) {
  Rig r;
  // A bus beside the ego, 14 m long: its rear reaches behind the front-left camera's plane.
  AgentState bus = Car(0.0, 3.0);
  bus.length_m = 14.0;
  bus.width_m = 2.5;
  bus.height_m = 3.2;
  const auto masks = ObjectMasks(r.lookup, {bus}, {0, 0, 0}, r.mask);
  const int fl = Channel("CAM_FRONT_LEFT");
  ASSERT_FALSE(masks[fl].empty());
  // The bus's side as the camera sees it, 1 m and 2 m up (points the camera does see: a
  // pixel outside the image would read past the mask).
  for (const Eigen::Vector3d& p :
       {Eigen::Vector3d(5.0, 3.0, 1.0), Eigen::Vector3d(4.0, 3.0, 2.0)}) {
    const cv::Point px = PixelOf(r, fl, p);
    ASSERT_TRUE(cv::Rect(0, 0, masks[fl].cols, masks[fl].rows).contains(px)) << p.transpose();
    EXPECT_EQ(masks[fl].at<uint8_t>(px), 255) << p.transpose();
  }
}

TEST(ObjectMask, FarBoxesAndBoxesWithoutASizeAreNotMasked) {
  Rig r;
  AgentState flat = Car(10.0, 0.0);
  flat.height_m = 0.0;
  int masked = 0;
  const auto masks = ObjectMasks(r.lookup, {Car(80.0, 0.0), flat}, {0, 0, 0}, r.mask, &masked);
  EXPECT_EQ(masked, 0);
  for (const auto& m : masks) EXPECT_TRUE(m.empty());
}

TEST(ObjectMask, MaskedPixelsAreNotSampledIntoTheBev) {
  Rig r;
  std::vector<cv::Mat> images;
  for (size_t i = 0; i < r.lookup.rig().size(); ++i)
    images.emplace_back(r.lookup.Height(static_cast<int>(i)), r.lookup.Width(static_cast<int>(i)),
                        CV_8UC1, cv::Scalar(90));
  const auto masks = ObjectMasks(r.lookup, {Car(12.0, 0.0)}, {0, 0, 0}, r.mask);
  const BevImage plain = SampleBev(r.lookup, images);
  const BevImage masked = SampleBev(r.lookup, images, {}, {}, masks);
  const Eigen::Vector2d under = r.grid.ToGrid({12.0, 0.0}), beside = r.grid.ToGrid({12.0, 5.0});
  const auto at = [](const BevImage& b, const Eigen::Vector2d& g) {
    return b.observed.at<uint8_t>(static_cast<int>(g.x()), static_cast<int>(g.y()));
  };
  EXPECT_EQ(at(plain, under), 255);
  EXPECT_EQ(at(masked, under), 0);  // only the front camera sees there, and it is masked
  EXPECT_EQ(at(masked, beside), 255);
  EXPECT_LT(masked.observed_fraction, plain.observed_fraction);
}

}  // namespace
}  // namespace mapunc::mapping
