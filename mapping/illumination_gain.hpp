// Shadows scale paint's contrast. A marking's top-hat is its brightness above the
// asphalt around it, so paint in a building's or a tree's shadow stands out by the
// shadow's factor less than the same paint in the sun (a shadow darkens the paint and
// the asphalt alike) and falls below the marking threshold. Scaling the top-hat by (the
// ego's asphalt / the local background) measures such a marking under the ego's light:
// the ratio of paint to asphalt, which a shadow does not change. Only upwards: dimming
// the markings on ground brighter than the ego's lost lines in the sun whenever the ego
// stood in a shadow (generated dev drives), and the cap keeps dark verges' and smears'
// specks from being raised as far as a deep shadow would need.
#pragma once

#include <opencv2/core.hpp>

namespace mapunc::mapping {

/// Per cell (CV_32F): `asphalt` / `background` (CV_8U, the markings removed), clamped to
/// [1, max_gain]; max_gain >= 1 (1: every gain is 1).
cv::Mat IlluminationGain(const cv::Mat& background, double asphalt, double max_gain);

/// `tophat` (CV_8U) times `gain` per cell, rounded and saturated to CV_8U.
cv::Mat ScaleByGain(const cv::Mat& tophat, const cv::Mat& gain);

}  // namespace mapunc::mapping
