// sigma' against a direct Monte-Carlo rotation of Laplace samples, and the
// frame round trips of points and covariances.
#include "prediction/spread_transform.hpp"

#include <gtest/gtest.h>

#include <random>

#include "prediction/agent_frame.hpp"
#include "prediction/map_context.hpp"
#include "tests/prediction/test_maps.hpp"
#include "tests/support/shipped_config.hpp"

namespace mapunc::prediction {
namespace {

using mapunc::testing::ShippedPredictorOptions;

// Samples Laplace(0, b) by inverse CDF.
double SampleLaplace(std::mt19937_64& rng, double b) {
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  const double x = u(rng);
  return -b * (x < 0 ? -1.0 : 1.0) * std::log(1.0 - 2.0 * std::abs(x));
}

struct Empirical {
  double sx, sy, cxy;
};

// Draws vertices Laplace(mu, b) in the map's ego frame, moves each sample to
// the global frame and into the agent frame with plain rigid transforms, and
// measures the spread there.
Empirical MonteCarlo(const MapVertex& v, const Pose2& ego, const Pose2& agent, int n,
                     uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<Eigen::Vector2d> xs;
  xs.reserve(n);
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector2d pe(v.x + SampleLaplace(rng, v.b_x), v.y + SampleLaplace(rng, v.b_y));
    const Eigen::Vector2d pa = agent.FromParent(ego.ToParent(pe));
    xs.push_back(pa);
    mean += pa;
  }
  mean /= n;
  double vx = 0, vy = 0, cxy = 0;
  for (const auto& p : xs) {
    vx += (p - mean).x() * (p - mean).x();
    vy += (p - mean).y() * (p - mean).y();
    cxy += (p - mean).x() * (p - mean).y();
  }
  return {std::sqrt(vx / n), std::sqrt(vy / n), cxy / n};
}

TEST(SpreadTransform, SigmaPrimeMatchesMonteCarloRotation) {
  const MapVertex v{12.0, -3.0, 0.2, 1.5};  // strongly anisotropic
  const std::vector<std::pair<double, double>> yaws = {
      {0.0, 0.0}, {0.0, 0.7}, {1.2, -0.4}, {-2.5, 2.9}, {kPi / 2, 0.0}, {0.3, 0.3 + kPi}};
  int case_id = 0;
  for (const auto& [ego_yaw, agent_yaw] : yaws) {
    const Pose2 ego{100.0, -40.0, ego_yaw};
    const Pose2 agent{95.0, -20.0, agent_yaw};
    const Empirical mc = MonteCarlo(v, ego, agent, 400000, 17 + case_id++);
    VectorMap map = testing::MakeMap({}, ego);
    MapElement e;
    e.vertices = {v};
    map.elements = {e};
    const auto in_agent = MapInAgentFrame(map, agent, true);
    ASSERT_EQ(in_agent.size(), 1u);
    const AgentFrameVertex& av = in_agent[0].vertices[0];
    EXPECT_NEAR(av.sigma.x(), mc.sx, 0.01 * mc.sx + 0.005) << ego_yaw << " " << agent_yaw;
    EXPECT_NEAR(av.sigma.y(), mc.sy, 0.01 * mc.sy + 0.005) << ego_yaw << " " << agent_yaw;
    EXPECT_NEAR(av.cov.xy, mc.cxy, 0.03 * (av.cov.xx + av.cov.yy) / 2 + 1e-3);
    // The mean moves rigidly.
    const Eigen::Vector2d expect = agent.FromParent(ego.ToParent({v.x, v.y}));
    EXPECT_NEAR((av.p - expect).norm(), 0.0, 1e-9);
    // The formula of DESIGN.md with theta = psi_E - psi_A.
    const Eigen::Vector2d f = TransformedSigma(v.b_x, v.b_y, ego_yaw - agent_yaw);
    EXPECT_NEAR(f.x(), av.sigma.x(), 1e-9);
    EXPECT_NEAR(f.y(), av.sigma.y(), 1e-9);
  }
}

TEST(SpreadTransform, WrongAnglesAreDetectedByTheMonteCarloCheck) {
  // Rotating b by the global->agent angle alone (ignoring the map's ego yaw)
  // is what the published adaptor does; the Monte-Carlo check rejects it.
  const MapVertex v{5.0, 2.0, 0.1, 2.0};
  const Pose2 ego{0.0, 0.0, 1.0};
  const Pose2 agent{3.0, 1.0, -0.2};
  const Empirical mc = MonteCarlo(v, ego, agent, 200000, 5);
  const Eigen::Vector2d wrong = TransformedSigma(v.b_x, v.b_y, -agent.yaw);
  EXPECT_GT(std::abs(wrong.x() - mc.sx), 0.2);
  const Eigen::Vector2d unrotated(std::sqrt(2.0) * v.b_x, std::sqrt(2.0) * v.b_y);
  EXPECT_GT(std::abs(unrotated.x() - mc.sx), 0.2);
}

TEST(SpreadTransform, AblationZeroesEverySpread) {
  VectorMap map = testing::MakeMap({testing::Line(1, MapClass::kBoundary, {{0, 0}, {10, 0}}, 1, 2)},
                                   {1, 2, 0.5});
  for (const auto& e : MapInAgentFrame(map, {0, 0, 0.3}, false))
    for (const auto& v : e.vertices) {
      EXPECT_EQ(v.sigma.x(), 0.0);
      EXPECT_EQ(v.sigma.y(), 0.0);
    }
}

TEST(SpreadTransform, CovarianceRotationPreservesTraceAndRoundTrips) {
  const Cov2 c{2.0, 0.3, 0.5};
  for (double t : {-3.0, -1.0, 0.0, 0.4, 2.2}) {
    const Cov2 r = c.Rotated(t);
    EXPECT_NEAR(r.xx + r.yy, c.xx + c.yy, 1e-12);
    EXPECT_NEAR(r.xx * r.yy - r.xy * r.xy, c.xx * c.yy - c.xy * c.xy, 1e-12);
    const Cov2 back = r.Rotated(-t);
    EXPECT_NEAR(back.xx, c.xx, 1e-12);
    EXPECT_NEAR(back.xy, c.xy, 1e-12);
    EXPECT_NEAR(back.yy, c.yy, 1e-12);
  }
}

TEST(AgentFrame, PointAndCovarianceRoundTrips) {
  const AgentFrame f({10.0, -5.0, 2.1});
  const Eigen::Vector2d g(3.0, 7.0);
  EXPECT_NEAR((f.ToGlobal(f.ToAgent(g)) - g).norm(), 0.0, 1e-12);
  // The agent's heading direction is +x in its frame.
  const Eigen::Vector2d ahead = f.ToAgent({10.0 + std::cos(2.1), -5.0 + std::sin(2.1)});
  EXPECT_NEAR(ahead.x(), 1.0, 1e-12);
  EXPECT_NEAR(ahead.y(), 0.0, 1e-12);
  const Cov2 c{1.0, 0.2, 3.0};
  const Cov2 back = f.CovToGlobal(f.CovToAgent(c));
  EXPECT_NEAR(back.xx, c.xx, 1e-12);
  EXPECT_NEAR(back.xy, c.xy, 1e-12);
  EXPECT_NEAR(back.yy, c.yy, 1e-12);
}

TEST(MapContext, MovesVerticesAndSpreadsToTheGlobalFrame) {
  const Pose2 ego{50.0, 20.0, kPi / 2};  // ego facing global +y
  VectorMap map = testing::MakeMap(
      {testing::Line(1, MapClass::kBoundary, {{0, 5}, {20, 5}}, 0.1, 1.0, 2)}, ego);
  PredictorOptions o = ShippedPredictorOptions();
  const MapContext ctx = MapContext::Build(map, o);
  ASSERT_EQ(ctx.segments().size(), 1u);
  const auto& sg = ctx.segments()[0];
  // Ego (0, 5) is 5 m left of an ego facing +y: global (45, 20).
  EXPECT_NEAR(sg.a.x(), 45.0, 1e-9);
  EXPECT_NEAR(sg.a.y(), 20.0, 1e-9);
  // The large lateral (ego y) spread becomes global x spread.
  EXPECT_NEAR(sg.ca.xx, 2.0 * 1.0 * 1.0, 1e-9);
  EXPECT_NEAR(sg.ca.yy, 2.0 * 0.1 * 0.1, 1e-9);
  o.use_map_uncertainty = false;
  const MapContext zero = MapContext::Build(map, o);
  EXPECT_EQ(zero.segments()[0].ca.xx, 0.0);
  EXPECT_EQ(zero.segments()[0].ca.yy, 0.0);
  // Geometry is identical with and without uncertainty.
  EXPECT_EQ(zero.segments()[0].a, sg.a);
}

TEST(SpreadTransform, LaplaceCdf) {
  EXPECT_DOUBLE_EQ(LaplaceCdf(0.0, 1.0), 0.5);
  EXPECT_NEAR(LaplaceCdf(1.0, 1.0), 1.0 - 0.5 * std::exp(-1.0), 1e-12);
  EXPECT_NEAR(LaplaceCdf(-2.0, 0.5), 0.5 * std::exp(-4.0), 1e-12);
}

}  // namespace
}  // namespace mapunc::prediction
