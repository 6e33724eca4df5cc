// SameRig: a re-sent rig is recognised as the same, any change as a new one.
#include "common/camera_model.hpp"

#include <gtest/gtest.h>

namespace mapunc {
namespace {

std::vector<CameraCalibration> TwoCameras() {
  CameraCalibration front;
  front.channel = "CAM_FRONT";
  front.width = 1600;
  front.height = 900;
  front.fx = front.fy = 1266.4;
  front.cx = 816.3;
  front.cy = 491.5;
  front.sensor_to_ego.translation = {1.70, 0.02, 1.51};
  CameraCalibration back = front;
  back.channel = "CAM_BACK";
  back.sensor_to_ego.rotation =
      Eigen::Quaterniond(Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitY()));
  return {front, back};
}

TEST(CameraModel, SameRigIsExactAndSeesEveryField) {
  const auto rig = TwoCameras();
  EXPECT_TRUE(SameRig(rig, TwoCameras()));
  EXPECT_FALSE(SameRig(rig, {}));
  EXPECT_FALSE(SameRig(rig, {rig[0]}));
  auto other = rig;
  other[1].fx += 1e-9;
  EXPECT_FALSE(SameRig(rig, other));
  other = rig;
  other[0].sensor_to_ego.translation.z() += 0.01;
  EXPECT_FALSE(SameRig(rig, other));
  other = rig;
  other[1].sensor_to_ego.rotation =
      Eigen::Quaterniond(Eigen::AngleAxisd(M_PI - 0.001, Eigen::Vector3d::UnitY()));
  EXPECT_FALSE(SameRig(rig, other));
  other = rig;
  std::swap(other[0], other[1]);
  EXPECT_FALSE(SameRig(rig, other));  // the order is the rig's table order
}

}  // namespace
}  // namespace mapunc
