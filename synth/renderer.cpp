// Camera image synthesis (see renderer.hpp).
#include "synth/renderer.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <map>
#include <mutex>
#include <opencv2/imgproc.hpp>
#include <string>
#include <thread>

#if defined(__linux__)
#include <sys/mman.h>
#endif

#if defined(__SSE2__)
#include <emmintrin.h>
#endif
#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#endif

#include "synth/ground_texture.hpp"

namespace mapunc::synth {

const char* ConditionName(Condition c) {
  switch (c) {
    case Condition::kDay:
      return "day";
    case Condition::kNight:
      return "night";
    case Condition::kRain:
      return "rain";
  }
  return "day";
}

namespace {

using Vec3 = Eigen::Vector3d;
constexpr int kNoiseMargin = 128;
constexpr double kNear = 0.15;
constexpr double kNearBandM = 9.0;  // beyond: the half-resolution texture (less aliasing, cache)

struct Part {
  double x0, x1, y0, y1, z0, z1;  // box in the solid's frame
  Vec3 side_bgr, top_bgr;
  enum Extra { kNone, kVehicleLights, kWindows, kLamp } extra = kNone;
};

struct Solid {
  Pose2 pose;
  double half_l = 1.0, half_w = 1.0;
  std::vector<Part> parts;
  int id = 0;
};

Vec3 ToVec(const std::array<unsigned char, 3>& c) { return Vec3(c[0], c[1], c[2]); }

struct Style {
  Vec3 sky_zenith, sky_horizon, haze;
  cv::Scalar far_ground;
  double fog_m;
  double ambient, sun;
  int noise_sigma;
};

Style StyleOf(Condition c) {
  switch (c) {
    case Condition::kNight:
      return {Vec3(28, 14, 8),
              Vec3(60, 48, 42),
              Vec3(30, 26, 24),
              cv::Scalar(14, 18, 16),
              140.0,
              0.10,
              0.0,
              7};
    case Condition::kRain:
      return {Vec3(150, 148, 145),
              Vec3(185, 183, 180),
              Vec3(172, 170, 168),
              cv::Scalar(110, 115, 112),
              75.0,
              0.55,
              0.2,
              5};
    case Condition::kDay:
    default:
      return {Vec3(225, 165, 105),
              Vec3(235, 220, 205),
              Vec3(220, 212, 204),
              cv::Scalar(120, 150, 140),
              500.0,
              0.5,
              0.5,
              3};
  }
}

Eigen::Matrix3d RotZ(double yaw) {
  Eigen::Matrix3d r;
  const double c = std::cos(yaw), s = std::sin(yaw);
  r << c, -s, 0, s, c, 0, 0, 0, 1;
  return r;
}

unsigned char Sat(double v) {
  if (!(v > 0.0)) return 0;  // NaN too
  if (v >= 254.5) return 255;
  return static_cast<unsigned char>(static_cast<int>(v + 0.5));
}

}  // namespace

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

#if defined(__x86_64__) && defined(__GNUC__)
#define MAPUNC_SYNTH_AVX2 1
bool HaveAvx2() {
  static const bool have = __builtin_cpu_supports("avx2");
  return have;
}

/// Bilinear samples of a BGRX texture for n (a multiple of 4) pixels at the
/// 16.16 positions (x0 + k dx, y0 + k dy), all inside the texture, written as
/// BGR to o. Integer arithmetic identical to SceneRenderer::Impl::Bilinear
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

struct SceneRenderer::Impl {
  struct CamLayer {
    int r0 = 0, r1 = 0;         // first ground row; rows [0, r1) may hold sky
    int r_near = 0;             // rows >= r_near sample the full-resolution texture
    cv::Mat sky, sky_mask;      // r1 rows
    cv::Mat gain;               // rows [r0, H): 32 = 1.0 (night headlights), may be empty
    cv::Mat fog_keep, fog_add;  // rows [r0, H)
  };

  Impl(const World& w, Condition c, uint64_t seed, const std::vector<CameraCalibration>& r,
       const Vec2& lo, const Vec2& hi, const RenderOptions& o)
      : world(w), cond(c), rig(r), opt(o), style(StyleOf(c)), tex(lo, hi, o.texture_res_m) {
    Rng rng(seed, "ground");
    tex.DrawWorld(world, rng);
    if (opt.weather && cond == Condition::kNight) tex.ApplyNightLighting(world);
    if (opt.weather && cond == Condition::kRain) tex.ApplyWet();
    world_from_texel = tex.WorldFromTexel();
    cv::resize(tex.Image(), tex_half,
               cv::Size((tex.Image().cols + 1) / 2, (tex.Image().rows + 1) / 2), 0, 0,
               cv::INTER_AREA);
    Eigen::Matrix3d half = Eigen::Matrix3d::Identity();
    // Texel centre (i, j) of the half texture covers full texels 2i..2i+1: centre 2i + 0.5.
    half << 2, 0, 0.5, 0, 2, 0.5, 0, 0, 1;
    world_from_half = world_from_texel * half;
    tex4 = HugeMat(tex.Image().rows, tex.Image().cols, CV_8UC4, tex4_mem);
    half4 = HugeMat(tex_half.rows, tex_half.cols, CV_8UC4, half4_mem);
    cv::cvtColor(tex.Image(), tex4, cv::COLOR_BGR2BGRA);
    cv::cvtColor(tex_half, half4, cv::COLOR_BGR2BGRA);
    tex_half.release();
    if (!opt.weather) style = StyleOf(Condition::kDay), style.fog_m = 1e9;
    assets = SharedAssets();
    MakeStatics(seed);
  }

  CamLayer MakeLayer(const CameraCalibration& cam) const {
    CamLayer L;
    const int W = cam.width, H = cam.height;
    const Eigen::Matrix3d R = cam.sensor_to_ego.rotation.toRotationMatrix();
    const Vec3 t = cam.sensor_to_ego.translation;
    std::vector<double> dist(static_cast<size_t>(W) * H, -1.0);
    auto ground_point = [&](int u, int v) {
      const Vec3 d = R * Vec3((u - cam.cx) / cam.fx, (v - cam.cy) / cam.fy, 1.0);
      return Vec3(t + (t.z() / -d.z()) * d);
    };
    int r0 = H, r1 = 0;
    for (int v = 0; v < H; ++v)
      for (int u = 0; u < W; ++u) {
        const Vec3 d = R * Vec3((u - cam.cx) / cam.fx, (v - cam.cy) / cam.fy, 1.0);
        const size_t i = static_cast<size_t>(v) * W + u;
        if (d.z() < -1e-6) {
          const double s = t.z() / -d.z();
          const Vec3 g = t + s * d;
          const double dd = std::hypot(g.x() - t.x(), g.y() - t.y());
          if (dd < 400.0) {
            dist[i] = dd;
            r0 = std::min(r0, v);
            continue;
          }
        }
        r1 = std::max(r1, v + 1);
      }
    L.r0 = std::min(r0, H - 1);
    L.r1 = r1;
    L.r_near = H;
    for (int v = H - 1; v >= L.r0; --v) {
      const double d = dist[static_cast<size_t>(v) * W + W / 2];
      if (d < 0.0 || d > kNearBandM) break;
      L.r_near = v;
    }
    L.sky = cv::Mat(std::max(1, r1), W, CV_8UC3, cv::Scalar(0, 0, 0));
    L.sky_mask = cv::Mat(std::max(1, r1), W, CV_8UC1, cv::Scalar(0));
    for (int v = 0; v < r1; ++v)
      for (int u = 0; u < W; ++u) {
        const size_t i = static_cast<size_t>(v) * W + u;
        if (dist[i] >= 0.0) continue;
        const Vec3 d = (R * Vec3((u - cam.cx) / cam.fx, (v - cam.cy) / cam.fy, 1.0)).normalized();
        const double e =
            std::clamp(std::asin(std::max(-1.0, std::min(1.0, d.z()))) / 0.45, 0.0, 1.0);
        const Vec3 col = style.sky_horizon + (style.sky_zenith - style.sky_horizon) * std::sqrt(e);
        L.sky.at<cv::Vec3b>(v, u) = cv::Vec3b(Sat(col[0]), Sat(col[1]), Sat(col[2]));
        L.sky_mask.at<unsigned char>(v, u) = 255;
      }
    const int gh = H - L.r0;
    L.fog_keep = cv::Mat(gh, W, CV_8UC3);
    L.fog_add = cv::Mat(gh, W, CV_8UC3);
    const bool night = opt.weather && cond == Condition::kNight;
    if (night) L.gain = cv::Mat(gh, W, CV_8UC3);
    for (int v = L.r0; v < H; ++v)
      for (int u = 0; u < W; ++u) {
        const size_t i = static_cast<size_t>(v) * W + u;
        const double dd = dist[i] >= 0.0 ? dist[i] : 400.0;
        const double a = 1.0 - std::exp(-dd / style.fog_m);
        const unsigned char keep = Sat(255.0 * (1.0 - a));
        L.fog_keep.at<cv::Vec3b>(v - L.r0, u) = cv::Vec3b(keep, keep, keep);
        L.fog_add.at<cv::Vec3b>(v - L.r0, u) =
            cv::Vec3b(Sat(style.haze[0] * a), Sat(style.haze[1] * a), Sat(style.haze[2] * a));
        if (night) {
          double gw = 1.0, gr = 1.0;
          if (dist[i] >= 0.0) {
            const Vec3 g = ground_point(u, v);
            gw += HeadlightOnGround(g.x(), g.y());
            if (g.x() < -0.5)
              gr += 1.2 * std::exp(-std::hypot(g.x() + 0.5, g.y()) / 2.0);  // tail lights
          }
          L.gain.at<cv::Vec3b>(v - L.r0, u) =
              cv::Vec3b(Sat(32 * gw * 0.92), Sat(32 * gw * 0.97), Sat(32 * gw * gr));
        }
      }
    return L;
  }

  /// Extra light of the ego's headlights on a ground point (ego frame).
  static double HeadlightOnGround(double x, double y) {
    if (x < 1.8) return 0.0;
    const double r = std::hypot(x - 1.8, y);
    const double ang = std::atan2(y, x - 1.8);
    const double cone = std::exp(-(ang / 0.42) * (ang / 0.42));
    const double fall = std::min(1.0, std::pow(16.0 / std::max(r, 1.0), 1.7));
    const double near = std::clamp((r - 1.0) / 4.0, 0.0, 1.0);
    return 4.5 * cone * fall * near;
  }

  struct Assets {
    std::vector<CamLayer> layers;
    cv::Mat noise, streaks;  // noise: signed (CV_8SC3)
  };

  /// Per-camera layers and noise tiles depend only on the rig and the
  /// condition, not on the scene: built once and shared by all scenes.
  std::shared_ptr<const Assets> SharedAssets() const {
    static std::mutex mu;
    static std::map<std::string, std::shared_ptr<const Assets>> cache;
    std::string key = std::to_string(static_cast<int>(cond)) + (opt.weather ? "w" : "-") +
                      (opt.sensor_noise ? "n" : "-");
    for (const auto& c : rig) {
      char buf[160];
      std::snprintf(buf, sizeof(buf), "|%d,%d,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f",
                    c.width, c.height, c.fx, c.fy, c.cx, c.cy, c.sensor_to_ego.translation.x(),
                    c.sensor_to_ego.translation.y(), c.sensor_to_ego.translation.z(),
                    c.sensor_to_ego.rotation.x(), c.sensor_to_ego.rotation.y(),
                    c.sensor_to_ego.rotation.z());
      key += buf;
    }
    std::lock_guard<std::mutex> lock(mu);
    auto it = cache.find(key);
    if (it != cache.end()) return it->second;
    auto a = std::make_shared<Assets>();
    // Each layer depends only on its camera: built on opt.threads threads
    // (fixed partition), the noise tiles beside them.
    a->layers.resize(rig.size());
    const int n = std::max(1, std::min(opt.threads, static_cast<int>(rig.size())));
    std::vector<std::exception_ptr> errors(n);
    auto build = [&](int w) {
      try {
        for (size_t c = w; c < rig.size(); c += n) a->layers[c] = MakeLayer(rig[c]);
      } catch (...) {
        errors[w] = std::current_exception();
      }
    };
    std::vector<std::thread> pool;
    for (int w = 1; w < n; ++w) pool.emplace_back(build, w);
    MakeTiles(*a);
    build(0);
    for (auto& th : pool) th.join();
    for (const auto& e : errors)
      if (e) std::rethrow_exception(e);
    cache[key] = a;
    return a;
  }

  void MakeTiles(Assets& A) const {
    Rng rng(0x5EEDULL, "noise/" + std::string(ConditionName(cond)));
    // One signed tile (the old positive and negative tiles, one of which was
    // zero at every sample): |noise| <= 1.5 * 3.47 sigma fits easily.
    cv::Mat& noise = A.noise;
    cv::Mat& streaks = A.streaks;
    const int W = rig[0].width + kNoiseMargin, H = rig[0].height + kNoiseMargin;
    noise = cv::Mat(H, W, CV_8SC3);
    const double sigma = opt.sensor_noise ? style.noise_sigma : 0.0;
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
    if (opt.weather && cond == Condition::kRain) {
      streaks = cv::Mat(H, W, CV_8UC3, cv::Scalar(0, 0, 0));
      for (int k = 0; k < 900; ++k) {
        const cv::Point a(rng.Int(W), rng.Int(H));
        const double len = rng.Uniform(15.0, 45.0);
        const cv::Point b(a.x + static_cast<int>(len * 0.18), a.y + static_cast<int>(len));
        const int v = rng.Range(18, 45);
        cv::line(streaks, a, b, cv::Scalar(v, v, v), 1, cv::LINE_AA);
      }
    }
  }

  void MakeStatics(uint64_t seed) {
    Rng rng(seed, "statics");
    int id = 1000000;
    for (const auto& b : world.buildings) {
      Solid s;
      s.pose = b.pose;
      s.half_l = b.length_m / 2;
      s.half_w = b.width_m / 2;
      s.id = id++;
      const Vec3 c = ToVec(b.bgr);
      s.parts.push_back(
          {-s.half_l, s.half_l, -s.half_w, s.half_w, 0.0, b.height_m, c, c * 0.7, Part::kWindows});
      statics.push_back(s);
    }
    for (const auto& p : world.street_lights) {
      Solid s;
      s.pose = {p.x(), p.y(), 0.0};
      s.half_l = s.half_w = 0.3;
      s.id = id++;
      const Vec3 grey(105, 105, 110);
      s.parts.push_back({-0.08, 0.08, -0.08, 0.08, 0.0, 6.5, grey, grey, Part::kNone});
      s.parts.push_back({-0.3, 0.3, -0.18, 0.18, 6.5, 6.75, grey, grey, Part::kLamp});
      statics.push_back(s);
    }
    (void)rng;
  }

  static Solid AgentSolid(const RenderBox& b) {
    Solid s;
    s.pose = b.pose;
    s.id = b.id;
    const double L = b.length_m / 2, W = b.width_m / 2, H = b.height_m;
    s.half_l = L;
    s.half_w = W;
    const Vec3 c = ToVec(b.bgr);
    const Vec3 dark(25, 25, 28), glass(70, 58, 50);
    switch (b.kind) {
      case AgentKind::kPedestrian: {
        const Vec3 legs(45, 40, 40), skin(120, 150, 195);
        s.parts.push_back(
            {-0.25 * L, 0.25 * L, -0.6 * W, 0.6 * W, 0.0, 0.47 * H, legs, legs, Part::kNone});
        s.parts.push_back({-0.5 * L, 0.5 * L, -W, W, 0.47 * H, 0.84 * H, c, c, Part::kNone});
        s.parts.push_back({-0.12, 0.12, -0.11, 0.11, 0.86 * H, H, skin, skin * 0.6, Part::kNone});
        break;
      }
      case AgentKind::kTruck: {
        const Vec3 cargo(205, 205, 200);
        s.parts.push_back(
            {-L + 0.4, L - 0.4, -W + 0.1, W - 0.1, 0.0, 0.6, dark, dark, Part::kNone});
        s.parts.push_back({-L, L - 2.2, -W, W, 0.55, H, cargo, cargo * 0.9, Part::kVehicleLights});
        s.parts.push_back({L - 2.1, L, -W, W, 0.55, 0.8 * H, c, c, Part::kVehicleLights});
        break;
      }
      case AgentKind::kBus: {
        s.parts.push_back(
            {-L + 0.6, L - 0.6, -W + 0.1, W - 0.1, 0.0, 0.5, dark, dark, Part::kNone});
        s.parts.push_back({-L, L, -W, W, 0.35, H, c, c * 0.85, Part::kVehicleLights});
        s.parts.push_back(
            {-L + 0.4, L - 0.2, -W - 0.02, W + 0.02, 1.3, 2.5, glass, c * 0.85, Part::kNone});
        break;
      }
      case AgentKind::kCar:
      default: {
        s.parts.push_back(
            {-L + 0.35, L - 0.35, -W + 0.08, W - 0.08, 0.0, 0.38, dark, dark, Part::kNone});
        s.parts.push_back({-L, L, -W, W, 0.25, 0.55 * H, c, c, Part::kVehicleLights});
        s.parts.push_back(
            {-0.62 * L, 0.42 * L, -0.9 * W, 0.9 * W, 0.55 * H, H, glass, c, Part::kNone});
        break;
      }
    }
    return s;
  }

  struct Frame {
    Eigen::Matrix3d Rcw;  // world -> camera rotation
    Vec3 C;               // camera centre (world)
    const CameraCalibration* cam;
    Pose2 ego;
  };

  /// Light on a surface point for the current condition (1 = full daylight).
  double Lighting(const Frame& f, const Vec3& p, const Vec3& n) const {
    if (!opt.weather) return 1.0;
    const Vec3 sun = Vec3(0.35, 0.25, 0.9).normalized();
    double l = style.ambient + style.sun * std::max(0.0, n.dot(sun)) + (n.z() > 0.5 ? 0.08 : 0.0);
    if (cond == Condition::kNight) {
      const Vec2 e = f.ego.FromParent(Vec2(p.x(), p.y()));
      l += 0.22 * HeadlightOnGround(e.x(), e.y());
      double best = 1e9;
      for (const auto& s : world.street_lights)
        best = std::min(best, (s - Vec2(p.x(), p.y())).squaredNorm());
      l += 0.5 * std::exp(-best / (2.0 * 6.0 * 6.0));
    }
    return l;
  }

  /// Returns false when the face is entirely off the image (nothing drawn).
  bool FillFace(cv::Mat& img, const Frame& f, const std::array<Vec3, 4>& world_pts,
                const cv::Scalar& col) const {
    // Camera frame, clip at the near plane (a quad stays convex, at most 5
    // corners), project.
    Vec3 in[4];
    for (int i = 0; i < 4; ++i) in[i] = f.Rcw * (world_pts[i] - f.C);
    Vec3 clipped[5];
    int m = 0;
    for (int i = 0; i < 4; ++i) {
      const Vec3& a = in[i];
      const Vec3& b = in[(i + 1) % 4];
      const bool ia = a.z() >= kNear, ib = b.z() >= kNear;
      if (ia) clipped[m++] = a;
      if (ia != ib) {
        const double t = (kNear - a.z()) / (b.z() - a.z());
        clipped[m++] = a + t * (b - a);
      }
    }
    if (m < 3) return false;
    const CameraCalibration& c = *f.cam;
    cv::Point px[5];
    double umin = 1e18, umax = -1e18, vmin = 1e18, vmax = -1e18;
    for (int i = 0; i < m; ++i) {
      const Vec3& q = clipped[i];
      const double u = c.fx * q.x() / q.z() + c.cx, v = c.fy * q.y() / q.z() + c.cy;
      umin = std::min(umin, u), umax = std::max(umax, u), vmin = std::min(vmin, v),
      vmax = std::max(vmax, v);
      const double cu = std::clamp(u, -2e5, 2e5), cvv = std::clamp(v, -2e5, 2e5);
      px[i] = cv::Point(static_cast<int>(std::lround(cu * 16)),
                        static_cast<int>(std::lround(cvv * 16)));
    }
    if (umax < 0 || vmax < 0 || umin > c.width || vmin > c.height) return false;
    cv::fillConvexPoly(img, px, m, col, cv::LINE_AA, 4);
    return true;
  }

  cv::Scalar Shade(const Frame& f, const Vec3& base, const Vec3& p, const Vec3& n,
                   double dist) const {
    const double l = Lighting(f, p, n);
    const double a = 1.0 - std::exp(-dist / style.fog_m);
    const Vec3 c = base * l * (1.0 - a) + style.haze * a;
    return cv::Scalar(Sat(c[0]), Sat(c[1]), Sat(c[2]));
  }

  void DrawSolid(cv::Mat& img, const Frame& f, const Solid& s) const {
    const Eigen::Matrix3d R = RotZ(s.pose.yaw);
    const Vec3 o(s.pose.x, s.pose.y, 0.0);
    for (const Part& p : s.parts) {
      auto W = [&](double x, double y, double z) { return Vec3(R * Vec3(x, y, z) + o); };
      // Faces: +x (front), -x (rear), +y (left), -y (right), top.
      struct Face {
        Vec3 n_local;
        std::array<Vec3, 4> c;
        int which;  // 0 front, 1 rear, 2 left, 3 right, 4 top
      };
      const Face faces[5] = {
          {Vec3(1, 0, 0),
           {Vec3(p.x1, p.y0, p.z0), Vec3(p.x1, p.y1, p.z0), Vec3(p.x1, p.y1, p.z1),
            Vec3(p.x1, p.y0, p.z1)},
           0},
          {Vec3(-1, 0, 0),
           {Vec3(p.x0, p.y1, p.z0), Vec3(p.x0, p.y0, p.z0), Vec3(p.x0, p.y0, p.z1),
            Vec3(p.x0, p.y1, p.z1)},
           1},
          {Vec3(0, 1, 0),
           {Vec3(p.x1, p.y1, p.z0), Vec3(p.x0, p.y1, p.z0), Vec3(p.x0, p.y1, p.z1),
            Vec3(p.x1, p.y1, p.z1)},
           2},
          {Vec3(0, -1, 0),
           {Vec3(p.x0, p.y0, p.z0), Vec3(p.x1, p.y0, p.z0), Vec3(p.x1, p.y0, p.z1),
            Vec3(p.x0, p.y0, p.z1)},
           3},
          {Vec3(0, 0, 1),
           {Vec3(p.x0, p.y0, p.z1), Vec3(p.x1, p.y0, p.z1), Vec3(p.x1, p.y1, p.z1),
            Vec3(p.x0, p.y1, p.z1)},
           4},
      };
      for (const Face& fc : faces) {
        std::array<Vec3, 4> pts;
        Vec3 centre = Vec3::Zero();
        for (int k = 0; k < 4; ++k) {
          pts[k] = W(fc.c[k].x(), fc.c[k].y(), fc.c[k].z());
          centre += pts[k];
        }
        centre /= 4.0;
        const Vec3 n = R * fc.n_local;
        if (n.dot(centre - f.C) >= 0.0) continue;  // back face
        const double dist = (centre - f.C).norm();
        const Vec3& base = fc.which == 4 ? p.top_bgr : p.side_bgr;
        if (p.extra == Part::kLamp && cond == Condition::kNight && opt.weather) {
          FillFace(img, f, pts, cv::Scalar(200, 240, 255));
          continue;
        }
        // Lights and windows lie on the face: none of them shows when it does not.
        if (!FillFace(img, f, pts, Shade(f, base, centre, n, dist))) continue;
        if (p.extra == Part::kVehicleLights && (fc.which == 0 || fc.which == 1) && dist < 90.0)
          DrawVehicleLights(img, f, p, fc.which == 0, W, n, dist);
        if (p.extra == Part::kWindows && fc.which < 4 && dist < 90.0)
          DrawWindows(img, f, s, p, fc.which, W, n, dist);
      }
    }
  }

  template <typename ToWorld>
  void DrawVehicleLights(cv::Mat& img, const Frame& f, const Part& p, bool front, ToWorld W,
                         const Vec3& n, double dist) const {
    const bool night = cond == Condition::kNight && opt.weather;
    const double x = front ? p.x1 + 0.01 : p.x0 - 0.01;
    const double zb = p.z0 + 0.45 * (p.z1 - p.z0), zt = p.z0 + 0.8 * (p.z1 - p.z0);
    const double w = std::min(0.35, 0.25 * (p.y1 - p.y0));
    cv::Scalar col;
    if (front)
      col =
          night ? cv::Scalar(255, 255, 250) : Shade(f, Vec3(215, 220, 225), Vec3(0, 0, 0), n, dist);
    else
      col = night ? cv::Scalar(50, 50, 255) : Shade(f, Vec3(30, 30, 170), Vec3(0, 0, 0), n, dist);
    for (int side : {-1, 1}) {
      const double ya = side > 0 ? p.y1 - 0.08 - w : p.y0 + 0.08;
      const double yb = ya + w;
      FillFace(img, f, {W(x, ya, zb), W(x, yb, zb), W(x, yb, zt), W(x, ya, zt)}, col);
    }
  }

  template <typename ToWorld>
  void DrawWindows(cv::Mat& img, const Frame& f, const Solid& s, const Part& p, int which,
                   ToWorld W, const Vec3& n, double dist) const {
    const bool night = cond == Condition::kNight && opt.weather;
    const bool along_x = which >= 2;  // left/right faces span x
    const double a0 = along_x ? p.x0 : p.y0, a1 = along_x ? p.x1 : p.y1;
    const double fixed = which == 0   ? p.x1 + 0.02
                         : which == 1 ? p.x0 - 0.02
                         : which == 2 ? p.y1 + 0.02
                                      : p.y0 - 0.02;
    const cv::Scalar day_col =
        night ? cv::Scalar() : Shade(f, Vec3(95, 80, 70), Vec3(0, 0, 0), n, dist);
    int k = 0;
    for (double z = 1.2; z + 1.6 < p.z1; z += 3.2) {
      for (double a = a0 + 1.2; a + 1.3 < a1 - 0.8; a += 2.7, ++k) {
        const uint64_t h = Mix64(static_cast<uint64_t>(s.id) * 7919 + which * 131 + k);
        cv::Scalar col;
        if (night) {
          if ((h & 7) < 3)
            col = cv::Scalar(90, 190, 240);
          else
            col = cv::Scalar(18, 15, 14);
        } else {
          col = day_col;
        }
        auto P = [&](double u, double zz) { return along_x ? W(u, fixed, zz) : W(fixed, u, zz); };
        FillFace(img, f, {P(a, z), P(a + 1.3, z), P(a + 1.3, z + 1.5), P(a, z + 1.5)}, col);
      }
    }
  }

  void Render(int ci, const Pose2& ego, const std::vector<RenderBox>& agents, uint64_t key,
              cv::Mat& out) const {
    const CameraCalibration& cam = rig[ci];
    const CamLayer& L = assets->layers[ci];
    const int W = cam.width, H = cam.height;
    out.create(H, W, CV_8UC3);
    Frame f;
    f.cam = &cam;
    f.ego = ego;
    const Eigen::Matrix3d Rwe = RotZ(ego.yaw);
    const Eigen::Matrix3d Rwc = Rwe * cam.sensor_to_ego.rotation.toRotationMatrix();
    f.Rcw = Rwc.transpose();
    f.C = Vec3(ego.x, ego.y, 0.0) + Rwe * cam.sensor_to_ego.translation;
    // Ground: image <- world plane z = 0 <- texel.
    Eigen::Matrix3d K;
    K << cam.fx, 0, cam.cx, 0, cam.fy, cam.cy, 0, 0, 1;
    Eigen::Matrix3d P;
    P.col(0) = f.Rcw.col(0);
    P.col(1) = f.Rcw.col(1);
    P.col(2) = -f.Rcw * f.C;
    const Eigen::Matrix3d img_from_world = K * P;
    // Spans of 16 pixels in the far band, 32 near (linearisation error < 0.1 texel).
    WarpGround<16>(half4, (img_from_world * world_from_half).inverse(), L, L.r0, L.r_near, out);
    WarpGround<32>(tex4, (img_from_world * world_from_texel).inverse(), L, L.r_near, H, out);
    for (int v = 0; v < L.r1; ++v) {
      unsigned char* o = out.ptr<unsigned char>(v);
      const unsigned char* sky = L.sky.ptr<unsigned char>(v);
      if (v < L.r0) {
        std::memcpy(o, sky, static_cast<size_t>(W) * 3);
        continue;
      }
      const unsigned char* m = L.sky_mask.ptr<unsigned char>(v);
      for (int u = 0; u < W; ++u)
        if (m[u])
          o[3 * u] = sky[3 * u], o[3 * u + 1] = sky[3 * u + 1], o[3 * u + 2] = sky[3 * u + 2];
    }
    // Solids far to near.
    std::vector<std::pair<double, const Solid*>> order;
    std::vector<Solid> dyn;
    dyn.reserve(agents.size());
    for (const auto& b : agents) dyn.push_back(AgentSolid(b));
    auto consider = [&](const Solid& s) {
      const Vec2 c(f.C.x(), f.C.y());
      const Vec2 local = s.pose.FromParent(c);
      const Vec2 clamped(std::clamp(local.x(), -s.half_l, s.half_l),
                         std::clamp(local.y(), -s.half_w, s.half_w));
      const double d = (local - clamped).norm();
      if (d > 150.0) return;
      // Entirely behind the camera?
      const Vec3 cc = f.Rcw * (Vec3(s.pose.x, s.pose.y, 1.0) - f.C);
      if (cc.z() < -(std::hypot(s.half_l, s.half_w) + 1.0)) return;
      order.push_back({d, &s});
    };
    for (const auto& s : statics) consider(s);
    for (const auto& s : dyn) consider(s);
    std::stable_sort(order.begin(), order.end(), [](const auto& a, const auto& b) {
      if (a.first != b.first) return a.first > b.first;
      return a.second->id < b.second->id;
    });
    for (const auto& [d, s] : order) DrawSolid(out, f, *s);
    // Weather and sensor, one pass: rain contrast and streaks, then noise.
    const bool rain = opt.weather && cond == Condition::kRain;
    if (!rain && !opt.sensor_noise) return;
    int sx = 0, sy = 0, nx = 0, ny = 0;
    if (rain) {
      sx = static_cast<int>(Mix64(key ^ 0xA5A5) % kNoiseMargin);
      sy = static_cast<int>(Mix64(key ^ 0x5A5A) % kNoiseMargin);
    }
    if (opt.sensor_noise) {
      nx = static_cast<int>(Mix64(key) % kNoiseMargin);
      ny = static_cast<int>(Mix64(key + 1) % kNoiseMargin);
    }
    for (int v = 0; v < H; ++v) {
      unsigned char* o = out.ptr<unsigned char>(v);
      const int n = W * 3;
      const unsigned char* streak =
          rain ? assets->streaks.ptr<unsigned char>(v + sy) + 3 * sx : nullptr;
      const signed char* noise =
          opt.sensor_noise ? assets->noise.ptr<signed char>(v + ny) + 3 * nx : nullptr;
      if (rain && noise)
        RainNoiseRow(o, streak, noise, n);
      else if (rain)
        RainRow(o, streak, n);
      else
        NoiseRow(o, noise, n);
    }
  }

  /// Rain: lower contrast (0.84 x + 20) and add the streak layer.
  static void RainRow(unsigned char* __restrict o, const unsigned char* __restrict streak, int n) {
    for (int i = 0; i < n; ++i) {
      const unsigned c = ((o[i] * 215u + 5248u) >> 8) + streak[i];
      o[i] = static_cast<unsigned char>(c > 255u ? 255u : c);
    }
  }

  /// RainRow then NoiseRow in one pass.
  static void RainNoiseRow(unsigned char* __restrict o, const unsigned char* __restrict streak,
                           const signed char* __restrict noise, int n) {
    for (int i = 0; i < n; ++i) {
      unsigned c = ((o[i] * 215u + 5248u) >> 8) + streak[i];
      c = c > 255u ? 255u : c;
      const int d = static_cast<int>(c) + noise[i];
      o[i] = static_cast<unsigned char>(d < 0 ? 0 : (d > 255 ? 255 : d));
    }
  }

  static void NoiseRow(unsigned char* __restrict o, const signed char* __restrict noise, int n) {
    for (int i = 0; i < n; ++i) {
      const int c = o[i] + noise[i];
      o[i] = static_cast<unsigned char>(c < 0 ? 0 : (c > 255 ? 255 : c));
    }
  }

  /// Night headlight gain and distance haze on ground row v.
  void LightRow(const CamLayer& L, int v, unsigned char* __restrict o) const {
    if (!opt.weather) return;
    const int n = L.fog_keep.cols * 3;
    {
      const unsigned char* __restrict keep = L.fog_keep.ptr<unsigned char>(v - L.r0);
      const unsigned char* __restrict add = L.fog_add.ptr<unsigned char>(v - L.r0);
      if (!L.gain.empty()) {  // night: headlight gain (32 = 1), then haze
        const unsigned char* __restrict g = L.gain.ptr<unsigned char>(v - L.r0);
        for (int i = 0; i < n; ++i) {
          unsigned c = (o[i] * static_cast<unsigned>(g[i]) + 16u) >> 5;
          c = (c > 255u ? 255u : c) * static_cast<unsigned>(keep[i]) + 128u;
          c = ((c + (c >> 8)) >> 8) + add[i];
          o[i] = static_cast<unsigned char>(c > 255u ? 255u : c);
        }
        return;
      }
      for (int i = 0; i < n; ++i) {
        unsigned c = o[i] * static_cast<unsigned>(keep[i]) + 128u;  // keep 255 = 1
        c = ((c + (c >> 8)) >> 8) + add[i];
        o[i] = static_cast<unsigned char>(c > 255u ? 255u : c);
      }
    }
  }

  /// Bilinear BGR of the 2x2 BGRX texels at p (row step `step`), weights in
  /// 1/256: vertical first, then horizontal, each rounded (integer only, so the SSE2
  /// and the portable path give the same bytes).
  static void Bilinear(const unsigned char* p, size_t step, unsigned fx, unsigned fy,
                       unsigned char* o) {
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

  /// Rows [row0, row1) of `out` sample `src` (BGRX) bilinearly at
  /// src_from_img * (u, v, 1). The map is evaluated exactly every kSpan pixels
  /// and linearly (16.16 fixed point) in between: ground depth changes little
  /// along an image row (not at all without camera roll), so the error stays
  /// far below a texel (measured on the nuScenes rig: < 0.1 texel). Samples outside
  /// the texture get the far-ground colour.
  template <int kSpan>
  void WarpGround(const cv::Mat& src, const Eigen::Matrix3d& m, const CamLayer& L, int row0,
                  int row1, cv::Mat& out) const {
    constexpr double kOne = 65536.0;
    constexpr double kLimit = 1e6;  // texels; keeps the fixed-point values far from overflow
    const int W = out.cols;
    const int64_t wmax = src.cols - 1, hmax = src.rows - 1;
    const size_t step = src.step[0];
    const unsigned char* base = src.data;
#if MAPUNC_SYNTH_AVX2
    // 32-bit lane arithmetic: offsets and 16.16 coordinates must fit.
    const bool use_avx2 = opt.simd && HaveAvx2() && src.total() * 4 < (size_t{1} << 30) &&
                          src.cols < 16384 && src.rows < 16384;
#endif
    const unsigned char far[3] = {static_cast<unsigned char>(style.far_ground[0]),
                                  static_cast<unsigned char>(style.far_ground[1]),
                                  static_cast<unsigned char>(style.far_ground[2])};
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
          if (use_avx2 && n >= 4 && inside(x0, y0) &&
              inside(x0 + (n - 1) * dx, y0 + (n - 1) * dy)) {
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
      LightRow(L, v, o);  // while the row is in cache
    }
  }

  const World& world;
  Condition cond;
  std::vector<CameraCalibration> rig;
  RenderOptions opt;
  Style style;
  synth::GroundTexture tex;
  Eigen::Matrix3d world_from_texel, world_from_half;
  cv::Mat tex_half;
  // BGRX copies the warp samples (one 8-byte load per texel pair), on huge
  // pages where the system has them: the warp walks them in every direction.
  std::unique_ptr<void, void (*)(void*)> tex4_mem{nullptr, std::free},
      half4_mem{nullptr, std::free};
  cv::Mat tex4, half4;
  std::shared_ptr<const Assets> assets;
  std::vector<Solid> statics;
};

SceneRenderer::SceneRenderer(const World& world, Condition condition, uint64_t seed,
                             const std::vector<CameraCalibration>& rig, const Vec2& area_min,
                             const Vec2& area_max, const RenderOptions& options)
    : impl_(std::make_unique<Impl>(world, condition, seed, rig, area_min, area_max, options)) {}

SceneRenderer::~SceneRenderer() = default;

void SceneRenderer::Render(int cam, const Pose2& ego, const std::vector<RenderBox>& agents,
                           uint64_t noise_key, cv::Mat& out) const {
  impl_->Render(cam, ego, agents, noise_key, out);
}

const cv::Mat& SceneRenderer::GroundImage() const { return impl_->tex.Image(); }

void BoxesAt(const Traffic& traffic, double t_s, const Pose2& ego, double max_range_m,
             std::vector<RenderBox>* out) {
  out->clear();
  for (const auto& a : traffic.agents) {
    if (!a.ExistsAt(t_s, traffic.dt_s)) continue;
    const Pose2 p = a.PoseAt(t_s, traffic.dt_s);
    if (std::hypot(p.x - ego.x, p.y - ego.y) > max_range_m) continue;
    RenderBox b;
    b.pose = p;
    b.length_m = a.length_m;
    b.width_m = a.width_m;
    b.height_m = a.height_m;
    b.bgr = a.bgr;
    b.kind = a.kind;
    b.id = a.id;
    out->push_back(b);
  }
}

}  // namespace mapunc::synth
