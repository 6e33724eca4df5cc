// What every image of one camera shares, whatever the scene: which rows see
// ground and which sky, the sky itself, the distance haze on the ground and
// (at night) the ego's headlight and tail-light gain. Built once per camera
// and condition; applied to every ground row as it is sampled.
#pragma once

#include <opencv2/core.hpp>

#include "common/camera_model.hpp"
#include "synth/render_style.hpp"

namespace mapunc::synth {

/// Rows beyond this ground distance (m) sample the half-resolution texture (less aliasing, cache).
constexpr double kNearBandM = 9.0;

struct CamLayer {
  int r0 = 0, r1 = 0;         // first ground row; rows [0, r1) may hold sky
  int r_near = 0;             // rows >= r_near sample the full-resolution texture
  cv::Mat sky, sky_mask;      // r1 rows
  cv::Mat gain;               // rows [r0, H): 32 = 1.0 (night headlights), may be empty
  cv::Mat fog_keep, fog_add;  // rows [r0, H)
};

/// The layer of one camera for a condition's style (`weather` false: no headlights).
CamLayer MakeCameraLayer(const CameraCalibration& cam, const Style& style, Condition cond,
                         bool weather);

/// The sky above the horizon of the layer's camera (rows that see no ground).
void CopySky(const CamLayer& L, cv::Mat& out);

/// Night headlight gain and distance haze on ground row v (BGR, in place).
void LightRow(const CamLayer& L, int v, unsigned char* __restrict o);

}  // namespace mapunc::synth
