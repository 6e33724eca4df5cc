// A ground marker rendered alone by the generator's renderer, and where its
// yellow pixels lie: for the tests of where the renderer puts the ground.
#pragma once

#include <opencv2/core.hpp>

#include "synth/camera_rig.hpp"
#include "synth/renderer.hpp"

namespace mapunc::synth::testing {

/// Camera `cam` of the nuScenes rig seeing only `marker` (day, no weather, no
/// sensor noise) from `ego` with the body at `body`.
inline cv::Mat RenderMarkerAlone(const Marking& marker, int cam, const Pose2& ego,
                                 const BodyPose& body = {}, double texture_res_m = 0.06) {
  World w;
  w.markings.push_back(marker);
  RenderOptions opt;
  opt.sensor_noise = false;
  opt.weather = false;
  opt.texture_res_m = texture_res_m;
  const SceneRenderer r(w, Condition::kDay, 1, NuScenesRig(), Vec2(ego.x - 25, ego.y - 25),
                        Vec2(ego.x + 25, ego.y + 25), opt);
  cv::Mat img;
  r.Render(cam, ego, {}, 0, img, body);
  return img;
}

struct PixelCentroid {
  double u = 0.0, v = 0.0;
  int count = 0;
};

/// Centroid of the yellow paint's pixels (strong red and green, little blue:
/// neither sky nor grass).
inline PixelCentroid YellowCentroid(const cv::Mat& img) {
  PixelCentroid c;
  double su = 0, sv = 0;
  for (int v = 0; v < img.rows; ++v)
    for (int u = 0; u < img.cols; ++u) {
      const cv::Vec3b px = img.at<cv::Vec3b>(v, u);
      if (px[2] > 150 && px[1] > 120 && px[0] < 120) su += u, sv += v, ++c.count;
    }
  if (c.count > 0) c.u = su / c.count, c.v = sv / c.count;
  return c;
}

}  // namespace mapunc::synth::testing
