// The rain and sensor-noise pass (see sensor_effects.hpp).
#include "synth/sensor_effects.hpp"

#include <algorithm>
#include <opencv2/imgproc.hpp>
#include <string>

#include "synth/rng.hpp"

namespace mapunc::synth {
namespace {

/// Rain: lower contrast (0.84 x + 20) and add the streak layer.
void RainRow(unsigned char* __restrict o, const unsigned char* __restrict streak, int n) {
  for (int i = 0; i < n; ++i) {
    const unsigned c = ((o[i] * 215u + 5248u) >> 8) + streak[i];
    o[i] = static_cast<unsigned char>(c > 255u ? 255u : c);
  }
}

/// RainRow then NoiseRow in one pass.
void RainNoiseRow(unsigned char* __restrict o, const unsigned char* __restrict streak,
                  const signed char* __restrict noise, int n) {
  for (int i = 0; i < n; ++i) {
    unsigned c = ((o[i] * 215u + 5248u) >> 8) + streak[i];
    c = c > 255u ? 255u : c;
    const int d = static_cast<int>(c) + noise[i];
    o[i] = static_cast<unsigned char>(d < 0 ? 0 : (d > 255 ? 255 : d));
  }
}

void NoiseRow(unsigned char* __restrict o, const signed char* __restrict noise, int n) {
  for (int i = 0; i < n; ++i) {
    const int c = o[i] + noise[i];
    o[i] = static_cast<unsigned char>(c < 0 ? 0 : (c > 255 ? 255 : c));
  }
}

}  // namespace

SensorTiles MakeSensorTiles(Condition cond, const Style& style, bool weather, bool sensor_noise,
                            int width, int height) {
  SensorTiles tiles;
  Rng rng(0x5EEDULL, "noise/" + std::string(ConditionName(cond)));
  // One signed tile: |noise| <= 1.5 * 3.47 sigma fits easily.
  cv::Mat& noise = tiles.noise;
  cv::Mat& streaks = tiles.streaks;
  const int W = width + kNoiseMargin, H = height + kNoiseMargin;
  noise = cv::Mat(H, W, CV_8SC3);
  const double sigma = sensor_noise ? style.noise_sigma : 0.0;
  for (int y = 0; y < H; ++y) {
    signed char* p = noise.ptr<signed char>(y);
    for (int x = 0; x < W; ++x) {
      const double luma = rng.Normalish() * sigma;
      for (int c = 0; c < 3; ++c) {
        const double v = luma + 0.5 * sigma * rng.Normalish();
        const int q = v > 0 ? Sat(v) : -static_cast<int>(Sat(-v));
        p[3 * x + c] = static_cast<signed char>(std::clamp(q, -127, 127));
      }
    }
  }
  if (weather && cond == Condition::kRain) {
    streaks = cv::Mat(H, W, CV_8UC3, cv::Scalar(0, 0, 0));
    for (int k = 0; k < 900; ++k) {
      const cv::Point a(rng.Int(W), rng.Int(H));
      const double len = rng.Uniform(15.0, 45.0);
      const cv::Point b(a.x + static_cast<int>(len * 0.18), a.y + static_cast<int>(len));
      const int v = rng.Range(18, 45);
      cv::line(streaks, a, b, cv::Scalar(v, v, v), 1, cv::LINE_AA);
    }
  }
  return tiles;
}

ResponseLut MakeResponseLut(const std::array<double, 3>& gains_bgr) {
  ResponseLut lut;
  for (int c = 0; c < 3; ++c)
    for (int v = 0; v < 256; ++v) lut[c][v] = Sat(v * gains_bgr[c]);
  return lut;
}

void ApplyCameraResponse(const ResponseLut& lut, cv::Mat& out) {
  for (int v = 0; v < out.rows; ++v) {
    unsigned char* o = out.ptr<unsigned char>(v);
    for (int u = 0; u < out.cols; ++u, o += 3) {
      o[0] = lut[0][o[0]];
      o[1] = lut[1][o[1]];
      o[2] = lut[2][o[2]];
    }
  }
}

void ApplySensorPass(const SensorTiles& tiles, uint64_t key, bool rain, bool noise_on,
                     cv::Mat& out) {
  if (!rain && !noise_on) return;
  const int W = out.cols, H = out.rows;
  int sx = 0, sy = 0, nx = 0, ny = 0;
  if (rain) {
    sx = static_cast<int>(Mix64(key ^ 0xA5A5) % kNoiseMargin);
    sy = static_cast<int>(Mix64(key ^ 0x5A5A) % kNoiseMargin);
  }
  if (noise_on) {
    nx = static_cast<int>(Mix64(key) % kNoiseMargin);
    ny = static_cast<int>(Mix64(key + 1) % kNoiseMargin);
  }
  for (int v = 0; v < H; ++v) {
    unsigned char* o = out.ptr<unsigned char>(v);
    const int n = W * 3;
    const unsigned char* streak =
        rain ? tiles.streaks.ptr<unsigned char>(v + sy) + 3 * sx : nullptr;
    const signed char* noise = noise_on ? tiles.noise.ptr<signed char>(v + ny) + 3 * nx : nullptr;
    if (rain && noise)
      RainNoiseRow(o, streak, noise, n);
    else if (rain)
      RainRow(o, streak, n);
    else
      NoiseRow(o, noise, n);
  }
}

}  // namespace mapunc::synth
