// The recording vehicle's own body where its cameras see it. A real rear camera
// looks over the boot lid, whose paint fills the bottom of its image (both
// nuScenes cities, one car model: 3-9 % of the height, highest at the centre);
// a mapper that takes every pixel for ground sees a bright band right behind the
// ego there, and draws a lateral line along it.
#pragma once

#include <opencv2/core.hpp>

namespace mapunc::synth {

/// Paints the boot lid over the bottom of a rear camera's image (BGR, 8-bit): light grey
/// paint times `light` (1 by day), its curved edge `rows` of the height high at the centre
/// and a third of that at the sides, brighter towards its edge (the sky's reflection).
/// Nothing for rows <= 0.
void DrawBootLid(double rows, double light, cv::Mat& image);

}  // namespace mapunc::synth
