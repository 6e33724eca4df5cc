// The perturbed rows' input: seeded, and its b is the scale of the error actually drawn.
#include "prediction/map_perturbation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "common/config_reader.hpp"
#include "tests/prediction/test_maps.hpp"

namespace mapunc::prediction {
namespace {

using testing::Line;
using testing::MakeMap;

MapPerturbationOptions ShippedPerturbation() {
  ConfigReader root =
      ConfigReader::FromFile(std::string(MAPUNC_SOURCE_DIR) + "/configs/map_perturbation.yaml");
  ConfigReader p = root.Child("perturbation");
  const MapPerturbationOptions o = ParseMapPerturbationOptions(p);
  p.Finish();
  return o;
}

// Shifts and rotations only: nothing dropped, added or cut.
MapPerturbationOptions GeometryOnly() {
  MapPerturbationOptions o = ShippedPerturbation();
  o.drop_rate = o.false_line_rate = o.boundary_cut_rate = 0.0;
  return o;
}

VectorMap ManyLines(int n) {
  std::vector<MapElement> els;
  for (int i = 0; i < n; ++i)
    els.push_back(Line(i + 1, static_cast<MapClass>(i % 4),
                       {{-20.0 + i % 7, -10.0 + i % 5}, {25.0, -10.0 + i % 5 + 0.3 * (i % 3)}}, 0.0,
                       0.0));
  return MakeMap(els, {3.0, 4.0, 0.5});
}

TEST(MapPerturbation, TheSameSeedAndStreamGiveTheSameMapAndOthersDoNot) {
  const MapPerturbationOptions o = ShippedPerturbation();
  const VectorMap truth = ManyLines(60);
  const VectorMap a = PerturbMap(truth, o, 17), b = PerturbMap(truth, o, 17);
  const VectorMap c = PerturbMap(truth, o, 18);
  MapPerturbationOptions other_seed = o;
  other_seed.seed += 1;
  const VectorMap d = PerturbMap(truth, other_seed, 17);
  ASSERT_EQ(a.elements.size(), b.elements.size());
  for (size_t i = 0; i < a.elements.size(); ++i)
    for (size_t k = 0; k < a.elements[i].vertices.size(); ++k) {
      EXPECT_EQ(a.elements[i].vertices[k].x, b.elements[i].vertices[k].x);
      EXPECT_EQ(a.elements[i].vertices[k].b_y, b.elements[i].vertices[k].b_y);
    }
  auto first_x = [](const VectorMap& m) { return m.elements.front().vertices.front().x; };
  EXPECT_NE(first_x(a), first_x(c));
  EXPECT_NE(first_x(a), first_x(d));
  EXPECT_EQ(a.ego_pose.yaw, truth.ego_pose.yaw);  // the frame is kept
}

TEST(MapPerturbation, OracleScaleIsTheScaleOfTheErrorDrawn) {
  MapPerturbationOptions o = GeometryOnly();
  o.rotation_arm_m = 1000.0;  // rotations negligible: each element is shifted rigidly by s
  const VectorMap truth = ManyLines(400);
  const VectorMap p = PerturbMap(truth, o, 5);
  ASSERT_EQ(p.elements.size(), truth.elements.size());
  double sum_ratio = 0.0;
  int n = 0;
  for (size_t i = 0; i < p.elements.size(); ++i) {
    const MapVertex& v0 = p.elements[i].vertices.front();
    const MapVertex& t0 = truth.elements[i].vertices.front();
    const double s = v0.b_x;
    EXPECT_GE(s, o.scale_min_m * (1.0 - 1e-9));
    EXPECT_LE(s, o.scale_max_m * (1.0 + 1e-3));
    for (size_t k = 0; k < p.elements[i].vertices.size(); ++k) {
      const MapVertex& v = p.elements[i].vertices[k];
      const MapVertex& t = truth.elements[i].vertices[k];
      EXPECT_NEAR(v.b_x, s, 1e-3 * s);  // one scale per element
      EXPECT_NEAR(v.b_y, s, 1e-3 * s);
      EXPECT_NEAR(v.x - t.x, v0.x - t0.x, 0.25 * s + 1e-6);  // a rigid shift
    }
    // |shift| / b is Exp(1) per axis: its mean over many elements is 1.
    sum_ratio += std::abs(v0.x - t0.x) / s + std::abs(v0.y - t0.y) / s;
    n += 2;
  }
  EXPECT_NEAR(sum_ratio / n, 1.0, 0.1);
}

TEST(MapPerturbation, RotationWidensTheOracleScaleTowardsTheEnds) {
  MapPerturbationOptions o = GeometryOnly();
  o.scale_min_m = o.scale_max_m = 0.5;
  o.rotation_arm_m = 10.0;
  const VectorMap p =
      PerturbMap(MakeMap({Line(1, MapClass::kDivider, {{-20, 0}, {20, 0}}, 0, 0)}), o, 3);
  const auto& v = p.elements[0].vertices;
  // Across the line (y) the error grows with the distance from the centre; along it, not.
  EXPECT_NEAR(v.front().b_y, 0.5 * std::sqrt(1.0 + 4.0), 1e-3);
  EXPECT_NEAR(v.front().b_x, 0.5, 1e-3);
  EXPECT_LT(v[v.size() / 2].b_y, 0.5 * 1.01);
}

TEST(MapPerturbation, DropsAddsAndCutsAtTheirRatesWithFalseLinesMarkedUnsure) {
  MapPerturbationOptions o = ShippedPerturbation();
  o.drop_rate = 0.2;
  o.false_line_rate = 0.3;
  o.boundary_cut_rate = 0.5;
  const VectorMap truth = ManyLines(800);
  PerturbationCounts n;
  const VectorMap p = PerturbMap(truth, o, 9, &n);
  EXPECT_EQ(n.elements, 800);
  EXPECT_NEAR(n.dropped / 800.0, 0.2, 0.04);
  EXPECT_NEAR(n.false_lines / 800.0, 0.3, 0.05);
  EXPECT_NEAR(n.cut / ((800 - n.dropped) / 4.0), 0.5, 0.1);  // boundaries only (1 in 4)
  EXPECT_EQ(static_cast<int>(p.elements.size()), 800 - n.dropped + n.false_lines);
  // The false lines (appended last) are at least their offset away, and their b says so.
  for (size_t i = p.elements.size() - n.false_lines; i < p.elements.size(); ++i)
    EXPECT_GE(p.elements[i].vertices.front().b_y, o.false_offset_min_m);
}

TEST(MapPerturbation, DrawZeroIsTheTicksOwnStreamAndFurtherDrawsDiffer) {
  const MapPerturbationOptions o = ShippedPerturbation();
  const VectorMap truth = ManyLines(60);
  auto first_x = [](const VectorMap& m) { return m.elements.front().vertices.front().x; };
  EXPECT_EQ(first_x(PerturbMap(truth, o, DrawStream(17, 0))), first_x(PerturbMap(truth, o, 17)));
  const double d1 = first_x(PerturbMap(truth, o, DrawStream(17, 1)));
  EXPECT_NE(d1, first_x(PerturbMap(truth, o, 17)));
  EXPECT_NE(d1, first_x(PerturbMap(truth, o, DrawStream(17, 2))));
  EXPECT_NE(d1, first_x(PerturbMap(truth, o, DrawStream(18, 1))));
}

TEST(MapPerturbation, ConfigMissingAKeyIsRefusedNamingIt) {
  ConfigReader root =
      ConfigReader::FromString("perturbation:\n  seed: 1\n  draws: 1\n", "test.yaml");
  EXPECT_THROW(
      {
        try {
          ParseMapPerturbationOptions(root.Child("perturbation"));
        } catch (const ConfigError& e) {
          EXPECT_NE(std::string(e.what()).find("scale_min_m"), std::string::npos) << e.what();
          throw;
        }
      },
      ConfigError);
}

}  // namespace
}  // namespace mapunc::prediction
