// A known ground point renders where the calibration projects it (±1 px) in
// every camera: a small painted square is drawn into an otherwise empty world
// and the centroid of its pixels is compared with CameraCalibration::Project.
#include <gtest/gtest.h>

#include <opencv2/core.hpp>
#include <vector>

#include "synth/camera_rig.hpp"
#include "tests/synth/marker_render.hpp"

namespace mapunc::synth {
namespace {

TEST(SynthProjection, GroundMarkerLandsOnTheCalibratedPixelInEveryCamera) {
  const auto rig = NuScenesRig();
  const Pose2 ego{250.0, 180.0, 0.7};
  for (int c = 0; c < 6; ++c) {
    for (double dist : {6.0, 11.0}) {
      const auto& cam = rig[c];
      const Eigen::Vector3d axis = cam.sensor_to_ego.rotation * Eigen::Vector3d(0, 0, 1);
      const Eigen::Vector2d dir = axis.head<2>().normalized();
      // Off the optical axis too, so the test is not only about the centre.
      const Eigen::Vector2d side(-dir.y(), dir.x());
      const Eigen::Vector2d p_ego =
          cam.sensor_to_ego.translation.head<2>() + dist * dir + 0.25 * dist * side;
      const Eigen::Vector2d p_world = ego.ToParent(p_ego);
      Marking m;
      const Eigen::Vector2d along = Pose2{0, 0, ego.yaw}.ToParent(dir);
      m.line = {p_world - 0.15 * along, p_world + 0.15 * along};
      m.width_m = 0.3;
      m.paint = Paint::kYellow;
      const testing::PixelCentroid blob =
          testing::YellowCentroid(testing::RenderMarkerAlone(m, c, ego, {}, 0.02));
      ASSERT_GT(blob.count, 20) << cam.channel << " marker not visible";
      // What the calibration predicts: the area centroid of the marker's
      // projected outline (perspective moves it a little off the projected centre).
      const Eigen::Vector2d side_e(-dir.y(), dir.x());
      std::vector<Eigen::Vector2d> q;
      for (const auto& c2 : {Eigen::Vector2d(-0.15, -0.15), Eigen::Vector2d(0.15, -0.15),
                             Eigen::Vector2d(0.15, 0.15), Eigen::Vector2d(-0.15, 0.15)}) {
        const Eigen::Vector2d g = p_ego + c2.x() * dir + c2.y() * side_e;
        const auto px = cam.Project(Eigen::Vector3d(g.x(), g.y(), 0.0));
        ASSERT_TRUE(px.has_value());
        q.push_back(*px);
      }
      double area = 0, cx = 0, cy = 0;
      for (size_t k = 0; k < 4; ++k) {
        const auto& a = q[k];
        const auto& b = q[(k + 1) % 4];
        const double cr = a.x() * b.y() - b.x() * a.y();
        area += cr, cx += (a.x() + b.x()) * cr, cy += (a.y() + b.y()) * cr;
      }
      cx /= 3 * area, cy /= 3 * area;
      EXPECT_NEAR(blob.u, cx, 1.0) << cam.channel << " at " << dist << " m";
      EXPECT_NEAR(blob.v, cy, 1.0) << cam.channel << " at " << dist << " m";
      // And the marker's centre point itself projects inside the rendered blob.
      const auto centre = cam.Project(Eigen::Vector3d(p_ego.x(), p_ego.y(), 0.0));
      ASSERT_TRUE(centre.has_value());
      EXPECT_NEAR(centre->x(), cx, 2.0);
      EXPECT_NEAR(centre->y(), cy, 2.0);
    }
  }
}

}  // namespace
}  // namespace mapunc::synth
