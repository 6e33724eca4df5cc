// What stands above the ground in a generated image: buildings, street
// lights, vehicles (body, cabin, lights, wheels) and pedestrians (legs, torso,
// head), each a set of boxes ("parts") drawn as shaded convex faces far to
// near (painter's algorithm), clipped at the camera's near plane.
#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <vector>

#include "common/camera_model.hpp"
#include "common/geometry.hpp"
#include "synth/render_style.hpp"
#include "synth/road_world.hpp"

namespace mapunc::synth {

struct Part {
  double x0, x1, y0, y1, z0, z1;  // box in the solid's frame
  Vec3 side_bgr, top_bgr;
  enum Extra { kNone, kVehicleLights, kWindows, kLamp } extra = kNone;
};

struct Solid {
  Pose2 pose;
  double half_l = 1.0, half_w = 1.0;
  std::vector<Part> parts;
  int id = 0;
};

/// The buildings and street lights of a world (ids from 1000000, after every agent's).
std::vector<Solid> StaticSolids(const World& world);
/// A vehicle or pedestrian as parts of its kind.
Solid AgentSolid(const RenderBox& box);

/// One camera's view of the world for one image.
struct CameraView {
  Eigen::Matrix3d Rcw;  // world -> camera rotation
  Vec3 C;               // camera centre (world)
  const CameraCalibration* cam = nullptr;
  Pose2 ego;
};

Eigen::Matrix3d RotZ(double yaw);

/// Draws solids with the light of a condition.
class SolidPainter {
 public:
  SolidPainter(const World& world, Condition cond, bool weather, const Style& style)
      : world_(world), cond_(cond), weather_(weather), style_(style) {}

  /// Every solid within 150 m and not entirely behind the camera, far to near (ties by id).
  void DrawFarToNear(cv::Mat& img, const CameraView& f, const std::vector<Solid>& statics,
                     const std::vector<Solid>& agents) const;

 private:
  double Lighting(const CameraView& f, const Vec3& p, const Vec3& n) const;
  bool FillFace(cv::Mat& img, const CameraView& f, const std::array<Vec3, 4>& world_pts,
                const cv::Scalar& col) const;
  cv::Scalar Shade(const CameraView& f, const Vec3& base, const Vec3& p, const Vec3& n,
                   double dist) const;
  void DrawSolid(cv::Mat& img, const CameraView& f, const Solid& s) const;
  template <typename ToWorld>
  void DrawVehicleLights(cv::Mat& img, const CameraView& f, const Part& p, bool front, ToWorld W,
                         const Vec3& n, double dist) const;
  template <typename ToWorld>
  void DrawWindows(cv::Mat& img, const CameraView& f, const Solid& s, const Part& p, int which,
                   ToWorld W, const Vec3& n, double dist) const;

  const World& world_;
  Condition cond_;
  bool weather_;
  Style style_;
};

}  // namespace mapunc::synth
