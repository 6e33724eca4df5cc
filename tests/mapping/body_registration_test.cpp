#include "mapping/body_registration.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <opencv2/imgproc.hpp>

#include "mapping/bev_image.hpp"
#include "mapping/body_tilt.hpp"
#include "mapping/ground_renderer.hpp"
#include "tests/support/shipped_config.hpp"
#include "tests/support/textured_ground.hpp"

namespace mapunc::mapping {
namespace {

using mapunc::testing::ShippedMapperOptions;
using mapunc::testing::TexturedGround;

// The rig rotated with the body (about the ego's origin, as the generator does).
std::vector<CameraCalibration> MovedRig(double pitch, double roll) {
  const Eigen::Quaterniond body(Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()) *
                                Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()));
  std::vector<CameraCalibration> rig = NuScenesRig();
  for (auto& cam : rig) {
    cam.sensor_to_ego.rotation = body * cam.sensor_to_ego.rotation;
    cam.sensor_to_ego.translation = body * cam.sensor_to_ego.translation;
  }
  return rig;
}

struct Fixture {
  MapperOptions opt = ShippedMapperOptions();
  BevGrid grid = BevGrid::Make(60.0, 30.0, 0.15);
  GroundLookup lookup{NuScenesRig(), grid, opt.bev, opt.uncertainty};
  GroundScene scene = TexturedGround();

  std::vector<cv::Mat> Images(const std::vector<CameraCalibration>& rig) const {
    std::vector<cv::Mat> out;
    for (const auto& cam : rig) {
      std::string error;
      out.push_back(DecodeToWorkingScale({}, RenderCamera(cam, scene, Pose2{}, 2.0, 5), cam.width,
                                         cam.height, opt.bev.decode_reduction, &error));
    }
    return out;
  }
  double MeanDifference(const BevImage& a, const BevImage& b) const {
    double s = 0;
    int n = 0;
    for (int i = 0; i < grid.size(); ++i)
      if (a.observed.data[i] && b.observed.data[i])
        s += std::abs(a.gray.data[i] - b.gray.data[i]), ++n;
    return n ? s / n : 1e9;
  }
};

TEST(BodyRegistration, FindsThePitchAndRollTheRigWasMovedByAndUndoesThem) {
  Fixture f;
  const BevImage rest = SampleBev(f.lookup, f.Images(NuScenesRig()));
  const double pitch = 0.006, roll = -0.004;
  const std::vector<cv::Mat> moved = f.Images(MovedRig(pitch, roll));
  const BodyEstimate est =
      EstimateBodyRotation(f.lookup, moved, rest.gray, rest.observed, BodyRegistrationOptions{});
  ASSERT_TRUE(est.found);
  EXPECT_GT(est.cells, 1000);
  EXPECT_NEAR(est.pitch_rad, pitch, 0.001);
  EXPECT_NEAR(est.roll_rad, roll, 0.001);
  // Sampled with the rotation undone, the moved rig's BEV is the ground at
  // rest again; sampled as it is, it is not.
  const BevImage as_is = SampleBev(f.lookup, moved);
  const BevImage undone =
      SampleBev(f.lookup, moved, {}, {}, {}, BodyWarps(NuScenesRig(), est.pitch_rad, est.roll_rad));
  EXPECT_LT(f.MeanDifference(undone, rest), 0.6 * f.MeanDifference(as_is, rest));
}

// The ego pose's tilt (body_tilt.hpp) and BodyWarps speak one convention: a
// rig moved with the body as a recorded pose says is sampled back to rest
// through the angles BodyTilt reads from that pose.
TEST(BodyRegistration, TheTiltReadFromTheEgoPoseUndoesTheRigsMotion) {
  Fixture f;
  const BevImage rest = SampleBev(f.lookup, f.Images(NuScenesRig()));
  const double pitch = 0.006, roll = -0.004, yaw = 0.8;
  BodyTilt tilt(2.0);
  for (int k = 0; k < 20; ++k)
    tilt.Add(k * 100'000'000LL,
             Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ())));
  tilt.Add(20 * 100'000'000LL,
           Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                              Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()) *
                              Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY())));
  const auto a = tilt.At(20 * 100'000'000LL);
  ASSERT_TRUE(a.has_value());
  const std::vector<cv::Mat> moved = f.Images(MovedRig(pitch, roll));
  const BevImage as_is = SampleBev(f.lookup, moved);
  const BevImage undone =
      SampleBev(f.lookup, moved, {}, {}, {}, BodyWarps(NuScenesRig(), a->pitch_rad, a->roll_rad));
  const BevImage wrong_way =
      SampleBev(f.lookup, moved, {}, {}, {}, BodyWarps(NuScenesRig(), -a->pitch_rad, -a->roll_rad));
  EXPECT_LT(f.MeanDifference(undone, rest), 0.6 * f.MeanDifference(as_is, rest));
  EXPECT_GT(f.MeanDifference(wrong_way, rest), f.MeanDifference(as_is, rest));
}

TEST(BodyRegistration, ARigAtRestIsLeftAtRest) {
  Fixture f;
  const std::vector<cv::Mat> images = f.Images(NuScenesRig());
  const BevImage rest = SampleBev(f.lookup, images);
  const BodyEstimate est =
      EstimateBodyRotation(f.lookup, images, rest.gray, rest.observed, BodyRegistrationOptions{});
  EXPECT_LT(std::abs(est.pitch_rad), 0.0006);
  EXPECT_LT(std::abs(est.roll_rad), 0.0006);
}

TEST(BodyRegistration, GroundWithoutTextureSaysNothing) {
  Fixture f;
  f.scene.polygons.clear();
  const std::vector<cv::Mat> images = f.Images(MovedRig(0.006, 0.0));
  const BevImage rest = SampleBev(f.lookup, f.Images(NuScenesRig()));
  const BodyEstimate est =
      EstimateBodyRotation(f.lookup, images, rest.gray, rest.observed, BodyRegistrationOptions{});
  EXPECT_FALSE(est.found);
  EXPECT_EQ(est.pitch_rad, 0.0);
}

}  // namespace
}  // namespace mapunc::mapping
