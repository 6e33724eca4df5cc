// Predictor timing: one prediction cycle (prepare the map, predict every agent,
// 6 modes x 30 steps) for 16, 64 and 256 agents on a 100-element map of 20
// vertices each, single-threaded. Prints p50/p99 and writes them as JSON:
//   agents.<n>.p50_ms, agents.<n>.p99_ms: whole cycle (map preparation included,
//     because a new map arrives every cycle), CPU time of this thread, so time the
//     shared machine spends on other processes is not counted;
//   agents.<n>.wall_p50_ms, agents.<n>.wall_p99_ms: the same cycles in wall time;
//   agents.<n>.predict_p50_ms / predict_p99_ms (CPU, without map preparation);
//   map_build.p50_ms / p99_ms;
//   agents.<n>.reference_p50_ms: a fixed arithmetic kernel (exp, log, a sort: the
//     predictor's mix) timed after every cycle. The shared machine's cores do not
//     always run at one speed (back-to-back runs of one binary measured p50 4.2
//     and 6.3 ms at 64 agents); when the reference moves with the cycle, the
//     machine did, not the predictor;
//   agents.<n>.p50_in_reference / p99_in_reference: each cycle over the
//     reference timed right after it, so a stretch of slow cycles does not
//     count as the predictor's tail. (The kernel runs between cycles and
//     may take some of the predictor's data out of the cache: compare cycles
//     with cycles measured the same way.)
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <vector>

#include "common/args.hpp"
#include "prediction/goal_predictor.hpp"
#include "prediction/map_context.hpp"

using namespace mapunc;
using namespace mapunc::prediction;

namespace {

MapElement Element(uint32_t id, MapClass cls, Eigen::Vector2d a, Eigen::Vector2d b, double bend,
                   std::mt19937& rng) {
  std::uniform_real_distribution<double> ub(0.05, 1.5);
  MapElement e;
  e.id = id;
  e.class_probs.fill(0.02);
  e.class_probs[static_cast<int>(cls)] = 0.94;
  e.score = 0.8;
  e.closed = cls == MapClass::kPedCrossing;
  const Eigen::Vector2d d = b - a, n(-d.y() / d.norm(), d.x() / d.norm());
  for (int i = 0; i < 20; ++i) {
    const double t = i / 19.0;
    const Eigen::Vector2d p = a + t * d + n * bend * 4.0 * t * (1.0 - t);
    const double far = std::abs(p.x()) / 30.0;
    e.vertices.push_back({p.x(), p.y(), ub(rng) * (0.3 + far), ub(rng) * (0.3 + far)});
  }
  return e;
}

// 100 elements: a four-lane road along x in 15 m pieces, a cross road, crossings.
VectorMap BenchMap(std::mt19937& rng) {
  VectorMap m;
  m.stamp_ns = 1;
  m.ego_pose = {100.0, 50.0, 0.3};
  uint32_t id = 0;
  std::uniform_real_distribution<double> bend(-0.5, 0.5);
  for (int c = 0; c < 4; ++c) {
    const double x0 = -30.0 + 15.0 * c, x1 = x0 + 15.0;
    for (double y : {-7.0, 7.0})
      m.elements.push_back(Element(id++, MapClass::kBoundary, {x0, y}, {x1, y}, bend(rng), rng));
    for (double y : {-3.5, 0.0, 3.5})
      m.elements.push_back(Element(id++, MapClass::kDivider, {x0, y}, {x1, y}, bend(rng), rng));
    for (double y : {-5.25, -1.75})
      m.elements.push_back(Element(id++, MapClass::kCenterline, {x1, y}, {x0, y}, 0.0, rng));
    for (double y : {1.75, 5.25})
      m.elements.push_back(Element(id++, MapClass::kCenterline, {x0, y}, {x1, y}, 0.0, rng));
  }
  // Cross road pieces along y, and crossings, until there are 100 elements.
  int k = 0;
  while (m.elements.size() < 100) {
    const double x = (k % 2 == 0 ? -12.0 : 12.0) + (k / 2 % 4) * 1.75;
    const double y0 = -15.0 + 7.5 * (k / 8 % 4);
    const MapClass cls =
        k % 5 == 4 ? MapClass::kPedCrossing
                   : (k % 3 == 0 ? MapClass::kBoundary
                                 : (k % 3 == 1 ? MapClass::kDivider : MapClass::kCenterline));
    m.elements.push_back(Element(id++, cls, {x, y0}, {x, y0 + 7.5}, bend(rng), rng));
    ++k;
  }
  return m;
}

std::vector<AgentTrack> BenchAgents(int n, const VectorMap& map, std::mt19937& rng) {
  std::uniform_real_distribution<double> ux(-28, 28), sp(0, 15), jitter(-0.5, 0.5);
  const double lanes[] = {-5.25, -1.75, 1.75, 5.25};
  std::vector<AgentTrack> out;
  for (int i = 0; i < n; ++i) {
    const double y = lanes[i % 4] + jitter(rng);
    const double yaw_ego = y < 0 ? mapunc::kPi : 0.0;
    const Eigen::Vector2d g = map.ego_pose.ToParent({ux(rng), y});
    const double yaw = WrapAngle(map.ego_pose.yaw + yaw_ego + 0.1 * jitter(rng));
    const double v = i % 10 == 9 ? 1.3 : sp(rng);
    AgentTrack t;
    t.id = i;
    t.cls = i % 10 == 9 ? AgentClass::kPedestrian : AgentClass::kVehicle;
    for (int k = 19; k >= 0; --k)
      t.history.push_back({g.x() - std::cos(yaw) * v * 0.1 * k, g.y() - std::sin(yaw) * v * 0.1 * k,
                           yaw, std::cos(yaw) * v, std::sin(yaw) * v});
    out.push_back(std::move(t));
  }
  return out;
}

double Percentile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<size_t>(q * (v.size() - 1) + 0.5))];
}

double Ms(std::chrono::steady_clock::time_point a, std::chrono::steady_clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}

// CPU time of the calling thread, milliseconds.
double ThreadCpuMs() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

// The reference kernel: fixed work, independent of the predictor's code (its
// result goes to a volatile so that it is computed).
volatile double g_reference_sink = 0.0;
double ReferenceKernel() {
  static std::vector<uint32_t> keys = [] {
    std::vector<uint32_t> v(4000);
    std::mt19937 r(5);
    for (auto& k : v) k = r();
    return v;
  }();
  double sum = 0.0;
  for (int k = 0; k < 20000; ++k) sum += std::exp(-1e-4 * k) * std::log1p(k);
  std::vector<uint32_t> v = keys;
  std::sort(v.begin(), v.end());
  return sum + v[v.size() / 2];
}

}  // namespace

static int Run(int argc, char** argv) {
  Args args(argc, argv, {"json", "iterations", "config"}, {});
  if (args.Help()) {
    std::printf(
        "bench_predictor [--json OUT] [--iterations N] [--config configs/predictor.yaml]\n"
        "  Times one prediction cycle (map preparation + all agents, 6 modes x 3 s) for 16, 64\n"
        "  and 256 agents on a 100-element map, single-threaded; writes "
        "agents.<n>.p50_ms/p99_ms.\n");
    return 0;
  }
  const int iterations = args.Int("iterations", 300);
  std::mt19937 rng(11);
  const VectorMap map = BenchMap(rng);
  auto cfg = mapunc::ConfigReader::FromFile(args.Get("config", "configs/predictor.yaml"));
  auto section = cfg.Child("predictor");
  const PredictorOptions options = mapunc::prediction::ParsePredictorOptions(section);
  section.Finish();
  const GoalPredictor predictor(options);
  nlohmann::json out;
  std::vector<double> builds;
  std::printf("map: %zu elements x 20 vertices; %d iterations per size\n", map.elements.size(),
              iterations);
  for (int n : {16, 64, 256}) {
    const auto agents = BenchAgents(n, map, rng);
    std::vector<double> cycle, predict, wall, reference, relative;
    double checksum = 0.0;
    for (int it = 0; it < iterations + 10; ++it) {
      const auto w0 = std::chrono::steady_clock::now();
      const double c0 = ThreadCpuMs();
      const MapContext ctx = MapContext::Build(map, options);
      const double c1 = ThreadCpuMs();
      const PredictionSet set = predictor.PredictAll(agents, &ctx, 1);
      const double c2 = ThreadCpuMs();
      const auto w2 = std::chrono::steady_clock::now();
      checksum += set.agents.back().modes[0].steps.back().x;
      const double r0 = ThreadCpuMs();
      g_reference_sink = g_reference_sink + ReferenceKernel();
      const double r1 = ThreadCpuMs();
      if (it < 10) continue;  // warm-up
      reference.push_back(r1 - r0);
      relative.push_back((c2 - c0) / std::max(1e-6, r1 - r0));
      builds.push_back(c1 - c0);
      predict.push_back(c2 - c1);
      cycle.push_back(c2 - c0);
      wall.push_back(Ms(w0, w2));
    }
    const double p50 = Percentile(cycle, 0.5), p99 = Percentile(cycle, 0.99);
    std::printf(
        "agents %3d: cycle CPU p50 %.3f ms  p99 %.3f ms | wall p50 %.3f  p99 %.3f | predict-only "
        "CPU "
        "p50 %.3f  p99 %.3f | reference p50 %.3f, cycle in references p50 %.1f  p99 %.1f  [%g]\n",
        n, p50, p99, Percentile(wall, 0.5), Percentile(wall, 0.99), Percentile(predict, 0.5),
        Percentile(predict, 0.99), Percentile(reference, 0.5), Percentile(relative, 0.5),
        Percentile(relative, 0.99), checksum / (iterations + 10));
    const std::string k = std::to_string(n);
    out["agents"][k]["p50_ms"] = p50;
    out["agents"][k]["p99_ms"] = p99;
    out["agents"][k]["wall_p50_ms"] = Percentile(wall, 0.5);
    out["agents"][k]["wall_p99_ms"] = Percentile(wall, 0.99);
    out["agents"][k]["predict_p50_ms"] = Percentile(predict, 0.5);
    out["agents"][k]["predict_p99_ms"] = Percentile(predict, 0.99);
    out["agents"][k]["reference_p50_ms"] = Percentile(reference, 0.5);
    out["agents"][k]["p50_in_reference"] = Percentile(relative, 0.5);
    out["agents"][k]["p99_in_reference"] = Percentile(relative, 0.99);
  }
  // A map without centerlines: the lanes are derived from dividers and boundaries.
  VectorMap no_lanes = map;
  no_lanes.elements.erase(
      std::remove_if(no_lanes.elements.begin(), no_lanes.elements.end(),
                     [](const MapElement& e) { return e.Label() == MapClass::kCenterline; }),
      no_lanes.elements.end());
  std::vector<double> derived;
  size_t derived_lanes = 0;
  for (int it = 0; it < iterations; ++it) {
    const double c0 = ThreadCpuMs();
    const MapContext ctx = MapContext::Build(no_lanes, options);
    derived.push_back(ThreadCpuMs() - c0);
    derived_lanes = ctx.lanes().size();
  }
  std::printf(
      "map preparation without centerlines (%zu elements, %zu lanes derived): p50 %.3f ms  "
      "p99 %.3f ms\n",
      no_lanes.elements.size(), derived_lanes, Percentile(derived, 0.5), Percentile(derived, 0.99));
  out["map_build_derived_lanes"]["p50_ms"] = Percentile(derived, 0.5);
  out["map_build_derived_lanes"]["p99_ms"] = Percentile(derived, 0.99);
  out["map_build"]["p50_ms"] = Percentile(builds, 0.5);
  out["map_build"]["p99_ms"] = Percentile(builds, 0.99);
  out["modes"] = options.num_modes;
  out["map_elements"] = map.elements.size();
  out["clock"] = "thread CPU time (p50_ms/p99_ms); wall time in wall_*";
  std::printf("map preparation: p50 %.3f ms  p99 %.3f ms\n", Percentile(builds, 0.5),
              Percentile(builds, 0.99));
  if (args.Has("json")) {
    std::ofstream f(args.Get("json"));
    f << out.dump(2) << "\n";
    if (!f) {
      std::fprintf(stderr, "cannot write %s\n", args.Get("json").c_str());
      return 1;
    }
  }
  return 0;
}

int main(int argc, char** argv) {
  return mapunc::RunOrReportFailure("bench_predictor", [&] { return Run(argc, argv); });
}
