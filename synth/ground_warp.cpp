// Ground sampling of the camera images (see ground_warp.hpp).
#include "synth/ground_warp.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <new>

#if defined(__linux__)
#include <sys/mman.h>
#endif

#if defined(__SSE2__)
#include <emmintrin.h>
#endif
#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#endif

namespace mapunc::synth {

/// A rows x cols matrix in memory aligned (and, on Linux, advised) for huge
/// pages; `mem` owns it. Only speed depends on this.
cv::Mat HugeMat(int rows, int cols, int type, std::unique_ptr<void, void (*)(void*)>& mem) {
  constexpr size_t kHuge = size_t{2} << 20;
  const size_t step = static_cast<size_t>(cols) * CV_ELEM_SIZE(type);
  const size_t bytes = (step * rows + kHuge - 1) / kHuge * kHuge;
  void* p = std::aligned_alloc(kHuge, bytes);
  if (p == nullptr) throw std::bad_alloc();
#if defined(__linux__)
  madvise(p, bytes, MADV_HUGEPAGE);
#endif
  mem.reset(p);
  return cv::Mat(rows, cols, type, p, step);
}

namespace {

#if defined(__x86_64__) && defined(__GNUC__)
#define MAPUNC_SYNTH_AVX2 1
bool HaveAvx2() {
  static const bool have = __builtin_cpu_supports("avx2");
  return have;
}

/// Bilinear samples of a BGRX texture for n (a multiple of 4) pixels at the
/// 16.16 positions (x0 + k dx, y0 + k dy), all inside the texture, written as
/// BGR to o. Integer arithmetic identical to Bilinear below
/// (rows first, each step rounded), so the bytes do not depend on the path.
__attribute__((target("avx2"))) void WarpSpanAvx2(const unsigned char* base, int32_t step,
                                                  int64_t x0, int64_t y0, int64_t dx, int64_t dy,
                                                  int n, unsigned char* o) {
  const int32_t xi = static_cast<int32_t>(x0 >> 16), yi = static_cast<int32_t>(y0 >> 16);
  const int32_t xf = static_cast<int32_t>(x0 & 0xFFFF), yf = static_cast<int32_t>(y0 & 0xFFFF);
  const __m128i k4 = _mm_setr_epi32(0, 1, 2, 3);
  const __m128i ddx = _mm_set1_epi32(static_cast<int32_t>(dx)),
                ddy = _mm_set1_epi32(static_cast<int32_t>(dy));
  const __m256i zero = _mm256_setzero_si256(), half = _mm256_set1_epi16(128);
  // Replicate a pixel's 16-bit weight (low or high half of a 64-bit lane).
  const __m256i rep_lo = _mm256_setr_epi8(0, 1, 0, 1, 0, 1, 0, 1, 0, 1, 0, 1, 0, 1, 0, 1, 0, 1, 0,
                                          1, 0, 1, 0, 1, 0, 1, 0, 1, 0, 1, 0, 1);
  const __m256i rep_hi = _mm256_setr_epi8(8, 9, 8, 9, 8, 9, 8, 9, 8, 9, 8, 9, 8, 9, 8, 9, 8, 9, 8,
                                          9, 8, 9, 8, 9, 8, 9, 8, 9, 8, 9, 8, 9);
  // Left weight for the first texel's four channels, right weight for the second's.
  const __m256i lr_lo = _mm256_setr_epi8(0, 1, 0, 1, 0, 1, 0, 1, 2, 3, 2, 3, 2, 3, 2, 3, 0, 1, 0, 1,
                                         0, 1, 0, 1, 2, 3, 2, 3, 2, 3, 2, 3);
  const __m256i lr_hi = _mm256_setr_epi8(8, 9, 8, 9, 8, 9, 8, 9, 10, 11, 10, 11, 10, 11, 10, 11, 8,
                                         9, 8, 9, 8, 9, 8, 9, 10, 11, 10, 11, 10, 11, 10, 11);
  const __m128i bgr = _mm_setr_epi8(0, 1, 2, 4, 5, 6, 8, 9, 10, 12, 13, 14, -1, -1, -1, -1);
  for (int g = 0; g < n; g += 4) {
    const __m128i kk = _mm_add_epi32(k4, _mm_set1_epi32(g));
    const __m128i xs = _mm_add_epi32(_mm_set1_epi32(xf), _mm_mullo_epi32(kk, ddx));
    const __m128i ys = _mm_add_epi32(_mm_set1_epi32(yf), _mm_mullo_epi32(kk, ddy));
    const __m128i ix = _mm_add_epi32(_mm_srai_epi32(xs, 16), _mm_set1_epi32(xi));
    const __m128i iy = _mm_add_epi32(_mm_srai_epi32(ys, 16), _mm_set1_epi32(yi));
    // Four texel pairs per row by plain loads: gathers are slower here.
    alignas(16) int32_t offs[4];
    _mm_store_si128(
        reinterpret_cast<__m128i*>(offs),
        _mm_add_epi32(_mm_mullo_epi32(iy, _mm_set1_epi32(step)), _mm_slli_epi32(ix, 2)));
    auto pair = [&](const unsigned char* q) {
      long long v;
      std::memcpy(&v, q, 8);
      return v;
    };
    const __m256i top = _mm256_setr_epi64x(pair(base + offs[0]), pair(base + offs[1]),
                                           pair(base + offs[2]), pair(base + offs[3]));
    const __m256i bot =
        _mm256_setr_epi64x(pair(base + step + offs[0]), pair(base + step + offs[1]),
                           pair(base + step + offs[2]), pair(base + step + offs[3]));
    const __m128i fx = _mm_and_si128(_mm_srli_epi32(xs, 8), _mm_set1_epi32(255));
    const __m128i fy = _mm_and_si128(_mm_srli_epi32(ys, 8), _mm_set1_epi32(255));
    // Per pixel (64-bit lane): [256 - fy, fy] and [256 - fx, fx] as 16-bit pairs.
    const __m256i wy = _mm256_cvtepu32_epi64(
        _mm_or_si128(_mm_sub_epi32(_mm_set1_epi32(256), fy), _mm_slli_epi32(fy, 16)));
    const __m256i wx = _mm256_cvtepu32_epi64(
        _mm_or_si128(_mm_sub_epi32(_mm_set1_epi32(256), fx), _mm_slli_epi32(fx, 16)));
    // Pixels 0 and 2 (unpacklo), 1 and 3 (unpackhi): two texels x four channels each.
    const __m256i t_lo = _mm256_unpacklo_epi8(top, zero), t_hi = _mm256_unpackhi_epi8(top, zero);
    const __m256i b_lo = _mm256_unpacklo_epi8(bot, zero), b_hi = _mm256_unpackhi_epi8(bot, zero);
    const __m256i wy0 = _mm256_shuffle_epi8(wy, rep_lo);  // 256 - fy of pixels 0 | 2
    const __m256i wy1 = _mm256_shuffle_epi8(_mm256_srli_epi64(wy, 16), rep_lo);
    const __m256i wy0h = _mm256_shuffle_epi8(wy, rep_hi);  // pixels 1 | 3
    const __m256i wy1h = _mm256_shuffle_epi8(_mm256_srli_epi64(wy, 16), rep_hi);
    const __m256i c_lo = _mm256_srli_epi16(
        _mm256_add_epi16(
            _mm256_add_epi16(_mm256_mullo_epi16(t_lo, wy0), _mm256_mullo_epi16(b_lo, wy1)), half),
        8);
    const __m256i c_hi = _mm256_srli_epi16(
        _mm256_add_epi16(
            _mm256_add_epi16(_mm256_mullo_epi16(t_hi, wy0h), _mm256_mullo_epi16(b_hi, wy1h)), half),
        8);
    __m256i h_lo = _mm256_mullo_epi16(c_lo, _mm256_shuffle_epi8(wx, lr_lo));
    __m256i h_hi = _mm256_mullo_epi16(c_hi, _mm256_shuffle_epi8(wx, lr_hi));
    h_lo = _mm256_add_epi16(h_lo, _mm256_bsrli_epi128(h_lo, 8));  // pixel 0 | 2 in lanes 0-3
    h_hi = _mm256_add_epi16(h_hi, _mm256_bsrli_epi128(h_hi, 8));  // pixel 1 | 3
    const __m256i sum =
        _mm256_srli_epi16(_mm256_add_epi16(_mm256_unpacklo_epi64(h_lo, h_hi), half), 8);
    const __m256i px = _mm256_packus_epi16(sum, sum);  // per 128-bit lane: BGRX BGRX (twice)
    const __m128i four = _mm_unpacklo_epi64(_mm256_castsi256_si128(px),
                                            _mm256_extracti128_si256(px, 1));  // pixels 0..3
    alignas(16) unsigned char tmp[16];
    _mm_store_si128(reinterpret_cast<__m128i*>(tmp), _mm_shuffle_epi8(four, bgr));
    std::memcpy(o + 3 * g, tmp, 12);
  }
}
#else
#define MAPUNC_SYNTH_AVX2 0
#endif

/// Bilinear BGR of the 2x2 BGRX texels at p (row step `step`), weights in
/// 1/256: vertical first, then horizontal, each rounded (integer only, so the SSE2
/// and the portable path give the same bytes).
void Bilinear(const unsigned char* p, size_t step, unsigned fx, unsigned fy, unsigned char* o) {
#if defined(__SSE2__)
  const __m128i zero = _mm_setzero_si128(), half = _mm_set1_epi16(128);
  uint64_t a, b;
  std::memcpy(&a, p, 8);
  std::memcpy(&b, p + step, 8);
  const __m128i top = _mm_unpacklo_epi8(_mm_cvtsi64_si128(static_cast<long long>(a)), zero);
  const __m128i bot = _mm_unpacklo_epi8(_mm_cvtsi64_si128(static_cast<long long>(b)), zero);
  const __m128i col = _mm_srli_epi16(
      _mm_add_epi16(
          _mm_add_epi16(_mm_mullo_epi16(top, _mm_set1_epi16(static_cast<short>(256 - fy))),
                        _mm_mullo_epi16(bot, _mm_set1_epi16(static_cast<short>(fy)))),
          half),
      8);
  const short wl = static_cast<short>(256 - fx), wr = static_cast<short>(fx);
  __m128i h = _mm_mullo_epi16(col, _mm_set_epi16(wr, wr, wr, wr, wl, wl, wl, wl));
  h = _mm_srli_epi16(_mm_add_epi16(_mm_add_epi16(h, _mm_srli_si128(h, 8)), half), 8);
  const uint32_t c = static_cast<uint32_t>(_mm_cvtsi128_si32(_mm_packus_epi16(h, h)));
  o[0] = static_cast<unsigned char>(c);
  o[1] = static_cast<unsigned char>(c >> 8);
  o[2] = static_cast<unsigned char>(c >> 16);
#else
  for (int ch = 0; ch < 3; ++ch) {
    const unsigned l = (p[ch] * (256 - fy) + p[step + ch] * fy + 128) >> 8;
    const unsigned r = (p[4 + ch] * (256 - fy) + p[step + 4 + ch] * fy + 128) >> 8;
    o[ch] = static_cast<unsigned char>((l * (256 - fx) + r * fx + 128) >> 8);
  }
#endif
}

}  // namespace

template <int kSpan>
void WarpGround(const cv::Mat& src, const GroundWarpSpec& spec, int row0, int row1, cv::Mat& out) {
  const Eigen::Matrix3d& m = spec.src_from_img;
  constexpr double kOne = 65536.0;
  constexpr double kLimit = 1e6;  // texels; keeps the fixed-point values far from overflow
  const int W = out.cols;
  const int64_t wmax = src.cols - 1, hmax = src.rows - 1;
  const size_t step = src.step[0];
  const unsigned char* base = src.data;
#if MAPUNC_SYNTH_AVX2
  // 32-bit lane arithmetic: offsets and 16.16 coordinates must fit.
  const bool use_avx2 = spec.simd && HaveAvx2() && src.total() * 4 < (size_t{1} << 30) &&
                        src.cols < 16384 && src.rows < 16384;
#endif
  const unsigned char* far = spec.far_bgr;
  auto fixed = [&](double u, double v, int64_t& x, int64_t& y) {
    const double w = m(2, 0) * u + m(2, 1) * v + m(2, 2);
    if (!(w > 1e-12)) return false;
    const double iw = 1.0 / w;
    const double sx = (m(0, 0) * u + m(0, 1) * v + m(0, 2)) * iw;
    const double sy = (m(1, 0) * u + m(1, 1) * v + m(1, 2)) * iw;
    if (!(std::abs(sx) < kLimit && std::abs(sy) < kLimit)) return false;
    // floor(s * kOne + 0.5) by truncation of a positive value (|s| < kLimit).
    constexpr double kBias = 1099511627776.0;  // 2^40
    x = static_cast<int64_t>(sx * kOne + (0.5 + kBias)) - int64_t{1099511627776};
    y = static_cast<int64_t>(sy * kOne + (0.5 + kBias)) - int64_t{1099511627776};
    return true;
  };
  auto sample = [&](int64_t x, int64_t y, unsigned char* o) {
    const int64_t ix = x >> 16, iy = y >> 16;
    if (static_cast<uint64_t>(ix) >= static_cast<uint64_t>(wmax) ||
        static_cast<uint64_t>(iy) >= static_cast<uint64_t>(hmax)) {
      o[0] = far[0], o[1] = far[1], o[2] = far[2];
      return;
    }
    const unsigned char* p = base + static_cast<size_t>(iy) * step + static_cast<size_t>(ix) * 4;
    Bilinear(p, step, static_cast<unsigned>(x >> 8) & 255u, static_cast<unsigned>(y >> 8) & 255u,
             o);
  };
  for (int v = row0; v < row1; ++v) {
    unsigned char* o = out.ptr<unsigned char>(v);
    int64_t xe = 0, ye = 0;  // the previous span's end is this span's start
    bool ok_e = fixed(0, v, xe, ye);
    for (int u0 = 0; u0 < W; u0 += kSpan) {
      const int n = std::min(kSpan, W - u0);
      int64_t x0 = xe, y0 = ye, x1 = 0, y1 = 0;
      const bool ok0 = ok_e;
      ok_e = fixed(u0 + kSpan, v, x1, y1);
      xe = x1, ye = y1;
      if (ok0 && ok_e) {
        const int64_t dx = (x1 - x0) / kSpan, dy = (y1 - y0) / kSpan;
        int k = 0;
#if MAPUNC_SYNTH_AVX2
        // The texture is a rectangle and the samples lie on a line: when
        // the first and the last are inside, all are.
        auto inside = [&](int64_t x, int64_t y) {
          return static_cast<uint64_t>(x >> 16) < static_cast<uint64_t>(wmax) &&
                 static_cast<uint64_t>(y >> 16) < static_cast<uint64_t>(hmax);
        };
        if (use_avx2 && n >= 4 && inside(x0, y0) && inside(x0 + (n - 1) * dx, y0 + (n - 1) * dy)) {
          k = n & ~3;
          WarpSpanAvx2(base, static_cast<int32_t>(step), x0, y0, dx, dy, k, o + 3 * u0);
          x0 += k * dx, y0 += k * dy;
        }
#endif
        for (; k < n; ++k, x0 += dx, y0 += dy) sample(x0, y0, o + 3 * (u0 + k));
      } else {
        for (int k = 0; k < n; ++k) {
          unsigned char* q = o + 3 * (u0 + k);
          int64_t x, y;
          if (fixed(u0 + k, v, x, y))
            sample(x, y, q);
          else
            q[0] = far[0], q[1] = far[1], q[2] = far[2];
        }
      }
    }
    if (spec.on_row) spec.on_row(v, o);  // while the row is in cache
  }
}

template void WarpGround<16>(const cv::Mat&, const GroundWarpSpec&, int, int, cv::Mat&);
template void WarpGround<32>(const cv::Mat&, const GroundWarpSpec&, int, int, cv::Mat&);

}  // namespace mapunc::synth
