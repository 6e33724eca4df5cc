// The last passes over a rendered image, one row at a time: the camera's
// exposure and white balance, rain (lower contrast and streaks) and sensor noise, both read from
// precomputed tiles at offsets derived from the image's key, so every image gets its own pattern
// without drawing random numbers per pixel.
#pragma once

#include <array>
#include <cstdint>
#include <opencv2/core.hpp>

#include "synth/render_style.hpp"

namespace mapunc::synth {

/// Tiles are this many pixels larger than the image in each direction (the offset range).
constexpr int kNoiseMargin = 128;

struct SensorTiles {
  cv::Mat noise;    // signed (CV_8SC3): luma sigma of the style plus half of it per channel
  cv::Mat streaks;  // rain only (CV_8UC3), else empty
};

/// The tiles of a condition for images of width x height (`sensor_noise` false: zero noise).
SensorTiles MakeSensorTiles(Condition cond, const Style& style, bool weather, bool sensor_noise,
                            int width, int height);

/// A camera's exposure and white balance as one table per channel (B, G, R): value -> value
/// times the channel's gain, rounded and saturated.
using ResponseLut = std::array<std::array<unsigned char, 256>, 3>;
ResponseLut MakeResponseLut(const std::array<double, 3>& gains_bgr);
/// Applies a camera response to every pixel of the BGR image.
void ApplyCameraResponse(const ResponseLut& lut, cv::Mat& out);

/// Applies rain (when `rain`) and noise (when `noise`) to the BGR image, at the
/// tile offsets of `key`.
void ApplySensorPass(const SensorTiles& tiles, uint64_t key, bool rain, bool noise, cv::Mat& out);

}  // namespace mapunc::synth
