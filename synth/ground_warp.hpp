// The ground of a camera image: a top-down BGRX texture sampled through the
// camera's ground-plane homography, row by row, bilinearly in integer
// arithmetic (an AVX2 kernel where the CPU has it; the portable path gives the
// same bytes). Also the huge-page allocation the textures live in.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <memory>
#include <opencv2/core.hpp>

namespace mapunc::synth {

/// A rows x cols matrix in memory aligned (and, on Linux, advised) for huge
/// pages; `mem` owns it. Only speed depends on this.
cv::Mat HugeMat(int rows, int cols, int type, std::unique_ptr<void, void (*)(void*)>& mem);

/// What the ground sampling of one image needs besides the texture.
struct GroundWarpSpec {
  Eigen::Matrix3d src_from_img;  // texel (u, v, 1) of image pixel (u, v, 1)
  unsigned char far_bgr[3]{};    // samples outside the texture
  bool simd = true;              // AVX2 where the CPU has it (same bytes)
  // Called for every finished row while it is still in cache (may be empty).
  std::function<void(int row, unsigned char* bgr)> on_row;
};

/// Rows [row0, row1) of `out` (BGR) sample `src` (BGRX) bilinearly at
/// spec.src_from_img * (u, v, 1). The map is evaluated exactly every kSpan
/// pixels and linearly (16.16 fixed point) in between: ground depth changes
/// little along an image row (not at all without camera roll), so the error
/// stays far below a texel (measured on the nuScenes rig: < 0.1 texel).
/// Instantiated for kSpan 16 and 32.
template <int kSpan>
void WarpGround(const cv::Mat& src, const GroundWarpSpec& spec, int row0, int row1, cv::Mat& out);

}  // namespace mapunc::synth
