#include "mapping/body_registration.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

namespace mapunc::mapping {
namespace {

// Grey-level differences beyond this are not the same ground (a car moved,
// a shadow came): they count as this much, whatever the rotation.
constexpr double kTruncateGrey = 40.0;
// A rotation is taken when it lowers the difference by at least this share.
constexpr double kMinGain = 0.02;
// Fewer textured cells than this say too little about two angles.
constexpr int kMinCells = 300;

struct Sample {
  int camera;
  int32_t pixel;  // working-scale index (nominal)
  float memory;   // the remembered grey level
};

double Bilinear(const cv::Mat& img, double u, double v) {
  const int u0 = static_cast<int>(std::floor(u)), v0 = static_cast<int>(std::floor(v));
  if (u0 < 0 || v0 < 0 || u0 + 1 >= img.cols || v0 + 1 >= img.rows) return -1.0;
  const double fu = u - u0, fv = v - v0;
  const uint8_t* a = img.ptr<uint8_t>(v0) + u0;
  const uint8_t* b = img.ptr<uint8_t>(v0 + 1) + u0;
  return (1 - fv) * ((1 - fu) * a[0] + fu * a[1]) + fv * ((1 - fu) * b[0] + fu * b[1]);
}

}  // namespace

std::vector<Eigen::Matrix3d> BodyWarps(const std::vector<CameraCalibration>& rig, double pitch_rad,
                                       double roll_rad) {
  const Eigen::Matrix3d body = (Eigen::AngleAxisd(roll_rad, Eigen::Vector3d::UnitX()) *
                                Eigen::AngleAxisd(pitch_rad, Eigen::Vector3d::UnitY()))
                                   .toRotationMatrix();
  std::vector<Eigen::Matrix3d> out;
  out.reserve(rig.size());
  for (const auto& cam : rig) {
    Eigen::Matrix3d k;
    k << cam.fx, 0, cam.cx, 0, cam.fy, cam.cy, 0, 0, 1;
    const Eigen::Matrix3d rc = cam.sensor_to_ego.rotation.toRotationMatrix();
    // A ray seen at p by the camera at rest is seen, with the body rotated,
    // at K Rc^T Rb^T Rc K^-1 p.
    out.push_back(k * rc.transpose() * body.transpose() * rc * k.inverse());
  }
  return out;
}

BodyEstimate EstimateBodyRotation(const GroundLookup& lookup, const std::vector<cv::Mat>& images,
                                  const cv::Mat& memory_gray, const cv::Mat& memory_known,
                                  const BodyRegistrationOptions& options) {
  BodyEstimate est;
  const BevGrid& grid = lookup.grid();
  if (memory_gray.rows != grid.rows || memory_gray.cols != grid.cols) return est;
  // Textured remembered cells seen now by their finest camera. The memory's
  // own edge (known next to unknown, grey 0) is no texture: only cells whose
  // eight neighbours are known too count.
  cv::Mat inside;
  cv::erode(memory_known, inside, cv::Mat());
  cv::Mat gx, gy;
  cv::Sobel(memory_gray, gx, CV_32F, 1, 0, 3, 0.125);
  cv::Sobel(memory_gray, gy, CV_32F, 0, 1, 3, 0.125);
  const auto& cells = lookup.cells();
  const int n_cam = static_cast<int>(images.size());
  std::vector<int> textured;
  for (int i = 0; i < grid.size(); ++i) {
    const CellView& v = cells[i].best;
    if (v.camera < 0 || v.camera >= n_cam || images[v.camera].empty()) continue;
    if (!inside.data[i]) continue;
    const float g = std::hypot(gx.ptr<float>()[i], gy.ptr<float>()[i]);
    if (g >= options.min_gradient) textured.push_back(i);
  }
  if (static_cast<int>(textured.size()) < kMinCells) return est;
  const size_t stride = std::max<size_t>(1, textured.size() / options.max_cells);
  std::vector<Sample> samples;
  for (size_t k = 0; k < textured.size(); k += stride) {
    const int i = textured[k];
    samples.push_back(
        {cells[i].best.camera, cells[i].best.pixel, static_cast<float>(memory_gray.data[i])});
  }
  est.cells = static_cast<int>(samples.size());

  const std::vector<CameraCalibration>& rig = lookup.rig();
  auto cost = [&](double pitch, double roll) {
    const std::vector<Eigen::Matrix3d> warps = BodyWarps(rig, pitch, roll);
    double sum = 0.0;
    for (const Sample& s : samples) {
      const cv::Mat& img = images[s.camera];
      double u = 0.0, v = 0.0;
      // Bilinear between pixel centres (at k + 0.5 in WarpedPoint's coordinates).
      const double value =
          WarpedPoint(warps[s.camera], s.pixel, img.cols, lookup.reduction(), &u, &v)
              ? Bilinear(img, u - 0.5, v - 0.5)
              : -1.0;
      const double d =
          value < 0.0 ? kTruncateGrey : std::min(kTruncateGrey, std::abs(value - s.memory));
      sum += d * d;
    }
    return sum;
  };
  // Pattern search: the difference is not smooth far from its minimum (the
  // truncation, texture repeating along lane lines), a few dozen evaluations
  // of a few thousand cells cost less than a millisecond each.
  const double at_rest = cost(0.0, 0.0);
  double x[2] = {0.0, 0.0}, best = at_rest;
  for (double step : {0.004, 0.002, 0.001, 0.0005}) {
    for (int moves = 0; moves < 3; ++moves) {
      double bx[2] = {x[0], x[1]}, bc = best;
      for (int k = 0; k < 2; ++k)
        for (double sgn : {-1.0, 1.0}) {
          double y[2] = {x[0], x[1]};
          y[k] = std::clamp(y[k] + sgn * step, -options.max_rad, options.max_rad);
          const double c = cost(y[0], y[1]);
          if (c < bc) bc = c, bx[0] = y[0], bx[1] = y[1];
        }
      if (bc >= best) break;
      best = bc, x[0] = bx[0], x[1] = bx[1];
    }
  }
  if (best < (1.0 - kMinGain) * at_rest) {
    est.pitch_rad = x[0];
    est.roll_rad = x[1];
    est.found = true;
  }
  return est;
}

}  // namespace mapunc::mapping
