#include "mapping/ground_lookup.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "mapping/bev_image.hpp"
#include "tests/support/shipped_config.hpp"

namespace mapunc::mapping {
namespace {

using mapunc::testing::ShippedMapperOptions;

// A level camera at height h looking along +x: camera x = -ego y, y = -ego z, z = ego x.
CameraCalibration LevelCamera(double h, double f) {
  CameraCalibration c;
  c.channel = "CAM_FRONT";
  c.width = 1600;
  c.height = 900;
  c.fx = c.fy = f;
  c.cx = 800;
  c.cy = 450;
  Eigen::Matrix3d r;
  r.col(0) = Eigen::Vector3d(0, -1, 0);  // camera x axis in the ego frame
  r.col(1) = Eigen::Vector3d(0, 0, -1);
  r.col(2) = Eigen::Vector3d(1, 0, 0);
  c.sensor_to_ego.rotation = Eigen::Quaterniond(r);
  c.sensor_to_ego.translation = Eigen::Vector3d(0, 0, h);
  return c;
}

// The shipped BEV options at full resolution, every camera's view taken however coarse.
BevOptions FullResolutionBev() {
  BevOptions bev = ShippedMapperOptions().bev;
  bev.decode_reduction = 1;
  bev.max_gsd_m = 100.0;
  return bev;
}

TEST(GroundLookup, PixelOfAGroundPointMatchesHandGeometry) {
  const double h = 1.5, f = 1000.0;
  const CameraCalibration cam = LevelCamera(h, f);
  // Ground point (x, y): u = cx - f y / x, v = cy + f h / x.
  const auto px = cam.Project({20.0, 2.0, 0.0});
  ASSERT_TRUE(px.has_value());
  EXPECT_NEAR(px->x(), 800.0 - 1000.0 * 2.0 / 20.0, 1e-9);
  EXPECT_NEAR(px->y(), 450.0 + 1000.0 * 1.5 / 20.0, 1e-9);
  Eigen::Vector2d g;
  ASSERT_TRUE(GroundLookup::GroundIntersection(cam, *px, &g));
  EXPECT_NEAR(g.x(), 20.0, 1e-9);
  EXPECT_NEAR(g.y(), 2.0, 1e-9);
  // Above the horizon the ray never meets the ground.
  EXPECT_FALSE(GroundLookup::GroundIntersection(cam, {800.0, 300.0}, &g));
}

TEST(GroundLookup, JacobianAndGsdFollowTheDistanceSquaredLaw) {
  const double h = 1.5, f = 1000.0, x = 20.0;
  const CameraCalibration cam = LevelCamera(h, f);
  const Eigen::Matrix2d j = GroundLookup::GroundJacobian(cam, {x, 0.0});
  // dv/dx = -f h / x^2, du/dy = -f / x, cross terms 0 on the optical axis.
  EXPECT_NEAR(j(1, 0), -f * h / (x * x), 1e-9);
  EXPECT_NEAR(j(0, 1), -f / x, 1e-9);
  EXPECT_NEAR(j(0, 0), 0.0, 1e-9);
  EXPECT_NEAR(j(1, 1), 0.0, 1e-9);

  BevOptions bev = FullResolutionBev();
  UncertaintyOptions unc = ShippedMapperOptions().uncertainty;
  unc.pitch_sigma_rad = 0.01;
  unc.yaw_sigma_rad = 0.0;
  unc.height_sigma_m = 0.0;
  const BevGrid grid = BevGrid::Make(60.0, 30.0, 0.5);
  const GroundLookup lookup({cam}, grid, bev, unc);
  // The cell whose centre is (20.25, 0.25).
  const Eigen::Vector2d rc = grid.ToGrid({20.25, 0.25});
  const int r = static_cast<int>(rc.x()), c = static_cast<int>(rc.y());
  const Eigen::Vector2d centre = grid.CellCentre(r, c);
  ASSERT_NEAR(centre.x(), 20.25, 1e-9);
  const CellGeometry& cell = lookup.Cell(r, c);
  ASSERT_EQ(cell.best.camera, 0);
  const double d = centre.x();
  EXPECT_NEAR(cell.gsd_m, d * d / (f * h), 0.02 * d * d / (f * h));  // range axis dominates
  EXPECT_NEAR(cell.pix_cov[0], std::pow(d * d / (f * h), 2), 0.05 * std::pow(d * d / (f * h), 2));
  // Pixel index: u = cx - f y / x, v = cy + f h / x (floored, row-major).
  const int u = static_cast<int>(800.0 - f * centre.y() / d);
  const int v = static_cast<int>(450.0 + f * h / d);
  EXPECT_EQ(cell.best.pixel, v * 1600 + u);
  // Tilt error: x = h / tan(a) -> dx/da = (x^2 + h^2) / h.
  const double sx = 0.01 * (d * d + h * h) / h;
  EXPECT_NEAR(std::sqrt(cell.pose_cov[0]), sx, 0.03 * sx);
  // Behind the camera nothing is seen.
  const Eigen::Vector2d back = grid.ToGrid({-10.25, 0.25});
  EXPECT_EQ(lookup.Cell(static_cast<int>(back.x()), static_cast<int>(back.y())).best.camera, -1);
}

TEST(GroundLookup, RowsThatShowTheVehicleItselfSeeNoGround) {
  // Ground row v = cy + f h / x: x = 4.25 m is row 803, x = 5.25 m row 736. With the
  // bottom tenth of the image (rows >= 810) the vehicle's own body, 4.25 m stays seen
  // and 3.75 m (row 850, in the image) is not.
  const CameraCalibration cam = LevelCamera(1.5, 1000.0);
  BevOptions bev = FullResolutionBev();
  const BevGrid grid = BevGrid::Make(60.0, 30.0, 0.5);
  auto seen = [&](const GroundLookup& lookup, double x) {
    const Eigen::Vector2d rc = grid.ToGrid({x, 0.25});
    return lookup.Cell(static_cast<int>(rc.x()), static_cast<int>(rc.y())).best.camera == 0;
  };
  bev.own_body.clear();
  const GroundLookup whole({cam}, grid, bev, ShippedMapperOptions().uncertainty);
  EXPECT_TRUE(seen(whole, 3.75));
  bev.own_body = {{"CAM_BACK", 0.5}};  // another camera's body rows change nothing here
  EXPECT_TRUE(seen(GroundLookup({cam}, grid, bev, ShippedMapperOptions().uncertainty), 3.75));
  bev.own_body = {{"CAM_FRONT", 0.9}};
  const GroundLookup masked({cam}, grid, bev, ShippedMapperOptions().uncertainty);
  EXPECT_FALSE(seen(masked, 3.75));
  EXPECT_TRUE(seen(masked, 4.25));
  EXPECT_TRUE(seen(masked, 5.25));
}

TEST(GroundLookup, GsdGrowsWithDistanceAndFinestCameraWins) {
  const CameraCalibration near_cam = LevelCamera(1.5, 1000.0);
  CameraCalibration tele = LevelCamera(1.5, 2000.0);
  tele.channel = "CAM_TELE";
  BevOptions bev = ShippedMapperOptions().bev;
  bev.decode_reduction = 2;
  bev.max_gsd_m = 100.0;
  const BevGrid grid = BevGrid::Make(60.0, 30.0, 0.5);
  const GroundLookup lookup({near_cam, tele}, grid, bev, ShippedMapperOptions().uncertainty);
  const Eigen::Vector2d a = grid.ToGrid({10.25, 0.25}), b = grid.ToGrid({25.25, 0.25});
  const CellGeometry& ca = lookup.Cell(static_cast<int>(a.x()), static_cast<int>(a.y()));
  const CellGeometry& cb = lookup.Cell(static_cast<int>(b.x()), static_cast<int>(b.y()));
  EXPECT_EQ(ca.best.camera, 1);  // twice the focal length: half the GSD
  EXPECT_EQ(ca.second.camera, 0);
  EXPECT_GT(cb.gsd_m, 5.0 * ca.gsd_m);  // (25.25 / 10.25)^2 ~ 6
  EXPECT_NEAR(ca.best.weight + ca.second.weight, 1.0, 1e-6);
  EXPECT_GT(ca.best.weight, ca.second.weight);
  EXPECT_EQ(lookup.Width(0), 800);
  EXPECT_EQ(lookup.Height(0), 450);
}

TEST(SampleBev, ReadsTheLookedUpPixelsAndFallsBackWhenACameraIsMissing) {
  const CameraCalibration a = LevelCamera(1.5, 1000.0);
  CameraCalibration b = LevelCamera(1.5, 1000.0);
  b.channel = "CAM_OTHER";
  BevOptions bev = FullResolutionBev();
  const BevGrid grid = BevGrid::Make(60.0, 30.0, 0.5);
  const GroundLookup lookup({a, b}, grid, bev, ShippedMapperOptions().uncertainty);
  cv::Mat ia(900, 1600, CV_8UC1, cv::Scalar(100)), ib(900, 1600, CV_8UC1, cv::Scalar(200));
  BevImage both = SampleBev(lookup, {ia, ib});
  const Eigen::Vector2d p = grid.ToGrid({15.25, 0.25});
  const int r = static_cast<int>(p.x()), c = static_cast<int>(p.y());
  EXPECT_EQ(both.observed.at<uint8_t>(r, c), 255);
  EXPECT_NEAR(both.gray.at<uint8_t>(r, c), 150, 1);  // equal GSD: equal blend
  BevImage only_b = SampleBev(lookup, {cv::Mat(), ib});
  EXPECT_EQ(only_b.gray.at<uint8_t>(r, c), 200);
  BevImage none = SampleBev(lookup, {cv::Mat(), cv::Mat()});
  EXPECT_EQ(none.observed.at<uint8_t>(r, c), 0);
  EXPECT_EQ(none.observed_fraction, 0.0);
}

TEST(SampleBev, CompensatesEgoMotionBetweenExposureAndMapStamp) {
  const CameraCalibration a = LevelCamera(1.5, 1000.0);
  BevOptions bev = FullResolutionBev();
  const BevGrid grid = BevGrid::Make(60.0, 30.0, 0.5);
  const GroundLookup lookup({a}, grid, bev, ShippedMapperOptions().uncertainty);
  // An image where ground row x = 15.25 m (exposure frame) is bright.
  cv::Mat img(900, 1600, CV_8UC1, cv::Scalar(50));
  const int v = static_cast<int>(450.0 + 1000.0 * 1.5 / 15.25);
  img.row(v).setTo(250);
  // At exposure the ego was 1 m behind its pose at the map stamp: the bright
  // ground row is at x = 14.25 m in the map's ego frame.
  const BevImage bev_img = SampleBev(lookup, {img}, {Pose2{-1.0, 0.0, 0.0}});
  const Eigen::Vector2d p = grid.ToGrid({14.25, 0.25});
  EXPECT_EQ(bev_img.gray.at<uint8_t>(static_cast<int>(p.x()), static_cast<int>(p.y())), 250);
  const Eigen::Vector2d q = grid.ToGrid({15.25, 0.25});
  EXPECT_EQ(bev_img.gray.at<uint8_t>(static_cast<int>(q.x()), static_cast<int>(q.y())), 50);
}

}  // namespace
}  // namespace mapunc::mapping
