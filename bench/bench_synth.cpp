// bench_synth: generation time of the drive generator, per keyframe and per
// stage (world + traffic, ground texture, one camera image by condition, JPEG
// encoding), on this machine. Prints figures; asserts nothing.
#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <limits>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <vector>

#include "common/args.hpp"
#include "synth/camera_rig.hpp"
#include "synth/drive_generator.hpp"
#include "synth/jpeg_encoder.hpp"
#include "synth/renderer.hpp"
#include "synth/road_world.hpp"
#include "synth/traffic.hpp"

namespace {

// Stage figures are this thread's CPU time: other load on the machine inflates
// wall time but not (much) CPU time.
struct Clock {
  using time_point = double;
  static double now() {
    timespec ts;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
  }
};
double Ms(double a) { return Clock::now() - a; }

}  // namespace

int main(int argc, char** argv) {
  mapunc::Args args(argc, argv, {"scenes", "duration-s", "threads", "out"}, {"stages-only"});
  if (args.Help()) {
    std::puts(
        "usage: bench_synth [--scenes K] [--duration-s T] [--threads N] [--out DIR] "
        "[--stages-only]\n"
        "Times the stages of one scene per condition, then a whole drive (default 3 scenes x 6 "
        "s),\n"
        "and prints the generation time per keyframe.");
    return 0;
  }
  using namespace mapunc::synth;
  cv::setNumThreads(1);
  const auto rig = NuScenesRig();
  std::printf("stage timings (CPU time of one thread)\n");
  for (Condition cond : {Condition::kDay, Condition::kNight, Condition::kRain}) {
    auto t = Clock::now();
    Rng wr(7, "bench/world");
    WorldOptions wo;
    World world = GenerateWorld(wr, wo);
    Rng tr(7, "bench/traffic");
    TrafficOptions to;
    to.duration_s = 10.0;
    Traffic traffic = SimulateTraffic(world, tr, to);
    const double world_ms = Ms(t);
    Vec2 lo(1e18, 1e18), hi(-1e18, -1e18);
    for (const auto& p : traffic.ego.poses) {
      lo = lo.cwiseMin(Vec2(p.x, p.y));
      hi = hi.cwiseMax(Vec2(p.x, p.y));
    }
    t = Clock::now();
    SceneRenderer renderer(world, cond, 7, rig, lo - Vec2(95, 95), hi + Vec2(95, 95));
    const double tex_ms = Ms(t);
    // Images along the ego's path (as a drive renders them: six cameras per
    // instant, instants 1/12 s apart), so caches see what they see in a drive.
    cv::Mat img;
    std::vector<uchar> buf;
    JpegEncoder jpeg(85);
    double render_ms = 0.0, jpeg_ms = 0.0, imencode_ms = 0.0;
    bool same_bytes = true;
    const int instants = 24;
    std::vector<RenderBox> boxes;
    for (int r = 0; r < instants; ++r) {
      const double ts = 4.0 + r / 12.0;
      const auto ego = traffic.ego.PoseAt(ts, traffic.dt_s);
      BoxesAt(traffic, ts, ego, std::numeric_limits<double>::infinity(), &boxes);
      for (int c = 0; c < 6; ++c) {
        t = Clock::now();
        renderer.Render(c, ego, boxes, 1234 + c + 10 * r, img);
        render_ms += Ms(t);
        t = Clock::now();
        const auto& bytes = jpeg.Encode(img);
        jpeg_ms += Ms(t);
        t = Clock::now();
        cv::imencode(".jpg", img, buf, {cv::IMWRITE_JPEG_QUALITY, 85});
        imencode_ms += Ms(t);
        same_bytes = same_bytes && bytes == std::vector<uint8_t>(buf.begin(), buf.end());
      }
    }
    const int reps = instants;
    std::printf(
        "  %-5s world+traffic(10 s)=%.0f ms  texture=%.0f ms  render=%.2f ms/image  jpeg=%.2f "
        "ms/image (cv::imencode %.2f ms, %s bytes)\n",
        ConditionName(cond), world_ms, tex_ms, render_ms / (6 * reps), jpeg_ms / (6 * reps),
        imencode_ms / (6 * reps), same_bytes ? "same" : "DIFFERENT");
  }
  if (args.Has("stages-only")) return 0;
  SynthOptions opt;
  opt.scenes = args.Int("scenes", 3);
  opt.duration_s = args.Double("duration-s", 6.0);
  opt.threads = args.Int("threads", 2);
  opt.out_dir = args.Get("out", "/tmp/bench_synth_drive");
  std::filesystem::remove_all(opt.out_dir);
  const auto s = GenerateDrive(opt);
  std::printf("drive: %d scenes x %.0f s, %d keyframes, %d images, %d threads\n", s.scenes,
              opt.duration_s, s.keyframes, s.images, opt.threads);
  std::printf("  world+traffic=%.2f s tables+map=%.2f s render+encode=%.2f s total=%.2f s\n",
              s.world_s, s.tables_s, s.render_s, s.total_s);
  std::printf("generation time per keyframe: %.1f ms (%.2f ms per image)\n",
              1000.0 * s.total_s / s.keyframes, 1000.0 * s.total_s / s.images);
  std::filesystem::remove_all(opt.out_dir);
  return 0;
}
