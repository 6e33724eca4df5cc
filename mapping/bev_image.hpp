// Decoding the camera images at the working scale and sampling them into the
// BEV grid through a GroundLookup.
#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "mapping/ground_lookup.hpp"

namespace mapunc::mapping {

struct BevImage {
  cv::Mat gray;      // CV_8UC1 rows x cols: blended ground brightness
  cv::Mat observed;  // CV_8UC1: 255 where at least one used camera saw the cell
  cv::Mat camera;    // CV_8SC1: index of the camera whose view dominates the cell, -1 none
  double observed_fraction = 0.0;
};

/// Decodes (or converts) one camera image to gray at 1/reduction of the
/// calibrated size (JPEG: decoded directly at the reduced scale). Returns an
/// empty Mat and sets `error` when the image is corrupt or of the wrong size.
cv::Mat DecodeToWorkingScale(const std::vector<uint8_t>& jpeg, const cv::Mat& decoded,
                             int calib_width, int calib_height, int reduction, std::string* error);

/// Samples the working-scale gray images (index = rig camera; empty = camera
/// not available) into the BEV. A cell's view whose camera is missing is
/// replaced by its other view, if any. `motion[i]`, when given, is the ego
/// pose at camera i's exposure expressed in the ego frame of the map's stamp:
/// the cell is then looked up where it was at that exposure (ego-motion
/// compensation for cameras exposed at different times). `gains[i]`, when
/// given, multiplies camera i's brightness (exposure alignment). `masks[i]`,
/// when given (working scale, 255 = covered by a tracked object: ObjectMasks),
/// keeps camera i from being sampled there: the cell takes its other view or
/// stays unobserved. `warps[i]`, when given, is where camera i sees what it
/// would see at rest (a homography on full-resolution pixels: the body's
/// rotation, body_registration.hpp).
BevImage SampleBev(const GroundLookup& lookup, const std::vector<cv::Mat>& images,
                   const std::vector<std::optional<Pose2>>& motion = {},
                   const std::vector<double>& gains = {}, const std::vector<cv::Mat>& masks = {},
                   const std::vector<Eigen::Matrix3d>& warps = {});

}  // namespace mapunc::mapping
