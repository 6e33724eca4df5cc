#include "mapping/evidence_score.hpp"

#include <gtest/gtest.h>

namespace mapunc::mapping {
namespace {

// A line along x from x0 to x1, points every 0.5 m, with evidence between
// e0 and e1 only (gap = distance to it), continued beyond it at both ends.
RawElement Line(double x0, double x1, double e0, double e1) {
  RawElement e;
  e.cls = MapClass::kBoundary;
  e.quality = 1.0;
  for (double x = x0; x <= x1 + 1e-9; x += 0.5) {
    e.line.emplace_back(x, 2.0);
    e.gap_m.push_back(std::max({0.0, e0 - x, x - e1}));
  }
  e.extrap_start_m = e0 - x0;
  e.extrap_end_m = x1 - e1;
  return e;
}

ScoreOptions Options(double exponent) {
  ScoreOptions o;
  o.seen_gap_m = 3.0;
  o.seen_exponent = exponent;
  o.full_length_m = 0.0;
  return o;
}

TEST(EvidenceScore, ALineContinuedFarBeyondItsEvidenceScoresBelowOneSeenThroughout) {
  const RawElement seen = Line(-30, 30, -30, 30);
  const RawElement guessed = Line(-30, 30, 0, 10);  // 10 m of 60 seen
  EXPECT_NEAR(SeenFraction(seen, 3.0, 1.0), 1.0, 1e-9);
  EXPECT_NEAR(SeenFraction(guessed, 3.0, 1.0), 10.0 / 60.0, 0.02);
  EXPECT_NEAR(EvidenceScore(seen, Options(1.0), 1.0), 1.0, 1e-9);
  EXPECT_LT(EvidenceScore(guessed, Options(1.0), 1.0), 0.2);
  EXPECT_NEAR(EvidenceScore(guessed, Options(0.0), 1.0), 1.0, 1e-9);  // off: quality alone
}

TEST(EvidenceScore, ALongHoleIsUnseenTheMiddleOfADashGapIsNot) {
  RawElement dashed = Line(0, 30, 0, 30), holed = Line(0, 30, 0, 30);
  for (size_t i = 0; i < dashed.line.size(); ++i) {
    const double x = dashed.line[i].x();
    const double in_gap = std::fmod(x, 9.0) - 3.0;  // 3 m dash, 6 m gap
    dashed.gap_m[i] = in_gap > 0 ? std::min(in_gap, 6.0 - in_gap) : 0.0;
    holed.gap_m[i] = x > 5 && x < 25 ? std::min(x - 5, 25 - x) : 0.0;  // 20 m without evidence
  }
  EXPECT_NEAR(SeenFraction(dashed, 3.0, 1.0), 1.0, 1e-9);
  EXPECT_NEAR(SeenFraction(holed, 3.0, 1.0), 1.0 - 14.0 / 30.0, 0.04);
}

TEST(EvidenceScore, ACrossingGrownFarToTheKerbsIsPartlyUnseen) {
  RawElement c;
  c.cls = MapClass::kPedCrossing;
  c.closed = true;
  c.quality = 1.0;
  c.line = {{0, -6}, {3, -6}, {3, 6}, {0, 6}};  // 12 m across the road
  c.grown_m = 1.0;                              // the usual gap to the kerbs
  EXPECT_NEAR(SeenFraction(c, 3.0, 1.0), 1.0, 1e-9);
  c.grown_m = 7.0;  // 6 m of stripes hidden
  EXPECT_NEAR(SeenFraction(c, 3.0, 1.0), 0.5, 1e-9);
}

TEST(EvidenceScore, ShortLinesScoreInProportionToTheirLength) {
  ScoreOptions o = Options(1.0);
  o.full_length_m = 10.0;
  EXPECT_NEAR(EvidenceScore(Line(0, 4, 0, 4), o, 1.0), 0.4, 0.01);
  EXPECT_NEAR(EvidenceScore(Line(0, 20, 0, 20), o, 1.0), 1.0, 1e-9);
}

TEST(EvidenceScore, ARoadEdgeScoresByTheStepAcrossIt) {
  ScoreOptions o = Options(1.0);
  o.edge_step_full = 2.0;
  RawElement e = Line(0, 30, 0, 30);
  e.edge_step = 0.0;  // not measured (a kerb stone found as a bright line)
  EXPECT_NEAR(EvidenceScore(e, o, 1.0), 1.0, 1e-9);
  e.edge_step = 2.5;  // a kerb to pavement
  EXPECT_NEAR(EvidenceScore(e, o, 1.0), 1.0, 1e-9);
  e.edge_step = 1.5;  // half-way between no evidence and full
  EXPECT_NEAR(EvidenceScore(e, o, 1.0), 0.5, 1e-9);
  e.edge_step = 0.8;  // a step below the region's own threshold: no road edge
  EXPECT_NEAR(EvidenceScore(e, o, 1.0), 0.0, 1e-9);
  o.edge_step_full = 1.0;  // off
  EXPECT_NEAR(EvidenceScore(e, o, 1.0), 1.0, 1e-9);
}

}  // namespace
}  // namespace mapunc::mapping
