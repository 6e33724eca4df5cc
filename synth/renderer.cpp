// Camera image synthesis (see renderer.hpp): the scene's ground texture, the
// shared per-camera layers and sensor tiles, and the order of the passes of one
// image. The passes themselves live in ground_warp (ground sampling),
// camera_layers (sky, haze, headlights), solids (everything above the ground)
// and sensor_effects (rain, noise).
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

#include "synth/camera_layers.hpp"
#include "synth/ground_texture.hpp"
#include "synth/ground_warp.hpp"
#include "synth/own_vehicle.hpp"
#include "synth/render_style.hpp"
#include "synth/sensor_effects.hpp"
#include "synth/solids.hpp"

namespace mapunc::synth {
namespace {

// Light left in a sun shadow: the ambient part only by day (the solids' light model, ambient
// 0.5 and sun 0.5, puts a shadowed road at about half its sunlit level), little under an
// overcast sky.
constexpr double kDayShadowLight = 0.5;
constexpr double kRainShadowLight = 0.85;

// The boot lid's paint lit by the sky (day), an overcast sky, and street lights.
double BootLidLight(Condition c) {
  return c == Condition::kNight ? 0.25 : c == Condition::kRain ? 0.75 : 1.0;
}

}  // namespace

struct SceneRenderer::Impl {
  Impl(const World& w, Condition c, uint64_t seed, const std::vector<CameraCalibration>& r,
       const Vec2& lo, const Vec2& hi, const RenderOptions& o)
      : world(w), cond(c), rig(r), opt(o), style(StyleOf(c)), tex(lo, hi, o.texture_res_m) {
    Rng rng(seed, "ground");
    tex.DrawWorld(world, rng, opt.paint_wear, seed);
    // Sun shadows: deep by day, faint under rain clouds, none at night.
    if (opt.weather && cond == Condition::kDay) tex.ApplyShadows(world, kDayShadowLight);
    if (opt.weather && cond == Condition::kRain) tex.ApplyShadows(world, kRainShadowLight);
    if (opt.weather && cond == Condition::kNight) tex.ApplyNightLighting(world);
    if (opt.weather && cond == Condition::kRain) tex.ApplyWet();
    for (const auto& g : opt.camera_gains) responses.push_back(MakeResponseLut(g));
    world_from_texel = tex.WorldFromTexel();
    cv::Mat tex_half;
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
    if (!opt.weather) style = StyleOf(Condition::kDay), style.fog_m = 1e9;
    assets = SharedAssets();
    statics = StaticSolids(world);
  }

  struct Assets {
    std::vector<CamLayer> layers;
    SensorTiles tiles;
  };

  /// Per-camera layers and sensor tiles depend only on the rig and the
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
    // (fixed partition), the sensor tiles beside them.
    a->layers.resize(rig.size());
    const int n = std::max(1, std::min(opt.threads, static_cast<int>(rig.size())));
    std::vector<std::exception_ptr> errors(n);
    auto build = [&](int w) {
      try {
        for (size_t c = w; c < rig.size(); c += n)
          a->layers[c] = MakeCameraLayer(rig[c], style, cond, opt.weather);
      } catch (...) {
        errors[w] = std::current_exception();
      }
    };
    std::vector<std::thread> pool;
    for (int w = 1; w < n; ++w) pool.emplace_back(build, w);
    a->tiles =
        MakeSensorTiles(cond, style, opt.weather, opt.sensor_noise, rig[0].width, rig[0].height);
    build(0);
    for (auto& th : pool) th.join();
    for (const auto& e : errors)
      if (e) std::rethrow_exception(e);
    cache[key] = a;
    return a;
  }

  void Render(int ci, const Pose2& ego, const std::vector<RenderBox>& agents, uint64_t key,
              cv::Mat& out, const BodyPose& body) const {
    const CameraCalibration& cam = rig[ci];
    const CamLayer& L = assets->layers[ci];
    const int W = cam.width, H = cam.height;
    out.create(H, W, CV_8UC3);
    CameraView f;
    f.cam = &cam;
    f.ego = ego;
    // The rig rides on the body: world <- ego (planar) <- body <- camera.
    const Eigen::Matrix3d Rwe = RotZ(ego.yaw);
    const Eigen::Matrix3d Rwb = Rwe * body.Rotation().toRotationMatrix();
    const Eigen::Matrix3d Rwc = Rwb * cam.sensor_to_ego.rotation.toRotationMatrix();
    f.Rcw = Rwc.transpose();
    f.C = Vec3(ego.x, ego.y, body.heave_m) + Rwb * cam.sensor_to_ego.translation;
    // Ground: image <- world plane z = 0 <- texel.
    Eigen::Matrix3d K;
    K << cam.fx, 0, cam.cx, 0, cam.fy, cam.cy, 0, 0, 1;
    Eigen::Matrix3d P;
    P.col(0) = f.Rcw.col(0);
    P.col(1) = f.Rcw.col(1);
    P.col(2) = -f.Rcw * f.C;
    const Eigen::Matrix3d img_from_world = K * P;
    GroundWarpSpec spec;
    for (int c = 0; c < 3; ++c) spec.far_bgr[c] = static_cast<unsigned char>(style.far_ground[c]);
    spec.simd = opt.simd;
    if (opt.weather) spec.on_row = [&L](int v, unsigned char* o) { LightRow(L, v, o); };
    // Spans of 16 pixels in the far band, 32 near (linearisation error < 0.1 texel).
    spec.src_from_img = (img_from_world * world_from_half).inverse();
    WarpGround<16>(half4, spec, L.r0, L.r_near, out);
    spec.src_from_img = (img_from_world * world_from_texel).inverse();
    WarpGround<32>(tex4, spec, L.r_near, H, out);
    CopySky(L, out);
    std::vector<Solid> dyn;
    dyn.reserve(agents.size());
    for (const auto& b : agents) dyn.push_back(AgentSolid(b));
    SolidPainter(world, cond, opt.weather, style).DrawFarToNear(out, f, statics, dyn);
    if (cam.channel == "CAM_BACK") DrawBootLid(opt.boot_lid, BootLidLight(cond), out);
    if (static_cast<size_t>(ci) < responses.size()) ApplyCameraResponse(responses[ci], out);
    // Weather and sensor, one pass: rain contrast and streaks, then noise.
    ApplySensorPass(assets->tiles, key, opt.weather && cond == Condition::kRain, opt.sensor_noise,
                    out);
  }

  const World& world;
  Condition cond;
  std::vector<CameraCalibration> rig;
  RenderOptions opt;
  Style style;
  synth::GroundTexture tex;
  Eigen::Matrix3d world_from_texel, world_from_half;
  // BGRX copies the warp samples (one 8-byte load per texel pair), on huge
  // pages where the system has them: the warp walks them in every direction.
  std::unique_ptr<void, void (*)(void*)> tex4_mem{nullptr, std::free},
      half4_mem{nullptr, std::free};
  cv::Mat tex4, half4;
  std::shared_ptr<const Assets> assets;
  std::vector<Solid> statics;
  std::vector<ResponseLut> responses;  // per camera; empty: all alike
};

SceneRenderer::SceneRenderer(const World& world, Condition condition, uint64_t seed,
                             const std::vector<CameraCalibration>& rig, const Vec2& area_min,
                             const Vec2& area_max, const RenderOptions& options)
    : impl_(std::make_unique<Impl>(world, condition, seed, rig, area_min, area_max, options)) {}

SceneRenderer::~SceneRenderer() = default;

void SceneRenderer::Render(int cam, const Pose2& ego, const std::vector<RenderBox>& agents,
                           uint64_t noise_key, cv::Mat& out, const BodyPose& body) const {
  impl_->Render(cam, ego, agents, noise_key, out, body);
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
