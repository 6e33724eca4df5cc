#include "prediction/mode_selection.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

namespace mapunc::prediction {
namespace {

// Goals every 1 m along y = offset from x0 to x1, scored by a Laplace in x about x_peak
// (scale `scale` m) plus `base`.
void AddLine(double offset, double x0, double x1, double x_peak, double scale, double base,
             std::vector<ModeCandidate>* goals) {
  for (double x = x0; x <= x1 + 1e-9; x += 1.0)
    goals->push_back({base - std::abs(x - x_peak) / scale, Eigen::Vector2d(x, offset), false});
}

// Does some chosen goal lie within r of p?
bool Covers(const std::vector<ModeCandidate>& goals, const std::vector<int>& chosen,
            const Eigen::Vector2d& p, double r) {
  for (int c : chosen)
    if ((goals[c].end - p).norm() <= r + 1e-9) return true;
  return false;
}

TEST(ModeSelection, GreedyTakesTheBestGoalsApartByTheRadius) {
  std::vector<ModeCandidate> goals;
  AddLine(0.0, 0.0, 40.0, 20.0, 3.0, 0.0, &goals);
  const SelectedModes m = SelectModes(goals, 6, 2.0, ModeSelection::kGreedy);
  ASSERT_EQ(m.goals.size(), 6u);
  EXPECT_TRUE(m.covered_mass.empty());
  EXPECT_DOUBLE_EQ(goals[m.goals[0]].end.x(), 20.0);
  // Inclusive suppression: goals 2 m from a chosen one are out, so modes are 3 m apart.
  for (size_t i = 0; i < m.goals.size(); ++i)
    for (size_t j = i + 1; j < m.goals.size(); ++j)
      EXPECT_GE((goals[m.goals[i]].end - goals[m.goals[j]].end).norm(), 3.0 - 1e-9);
}

TEST(ModeSelection, AGoalOffTheRoadIsNeverTheFirstMode) {
  std::vector<ModeCandidate> goals;
  AddLine(0.0, 0.0, 4.0, 2.0, 3.0, 0.0, &goals);             // five goals within 4 m
  goals.push_back({5.0, Eigen::Vector2d(30.0, 0.0), true});  // best score, but off the road
  for (ModeSelection how : {ModeSelection::kGreedy, ModeSelection::kCoverage}) {
    const SelectedModes m = SelectModes(goals, 3, 2.0, how, 1.0);
    ASSERT_EQ(m.goals.size(), 3u);
    EXPECT_DOUBLE_EQ(goals[m.goals[0]].end.x(), 2.0);
  }
  // Greedy: the on-road goals are all within 2 m of the first, so it fills up with the
  // off-road one next.
  const SelectedModes greedy = SelectModes(goals, 3, 2.0, ModeSelection::kGreedy);
  EXPECT_TRUE(goals[greedy.goals[1]].off_road);
}

TEST(ModeSelection, CoverageStartsAtTheBestGoal) {
  std::vector<ModeCandidate> goals;
  AddLine(0.0, 0.0, 40.0, 20.0, 3.0, 0.0, &goals);
  goals.push_back({1.0, Eigen::Vector2d(0.0, 0.0), false});  // a stationary goal, most likely
  const SelectedModes m = SelectModes(goals, 6, 2.0, ModeSelection::kCoverage, 1.0);
  ASSERT_EQ(m.goals.size(), 6u);
  EXPECT_EQ(m.goals[0], static_cast<int>(goals.size()) - 1);
}

// Besides the best goal, far off: three goals within a metre of one another, each less
// likely than a lone goal elsewhere. Greedy takes the lone goal next; coverage takes the
// cluster, which holds more (3 e^-1 = 1.10 against e^-0.5 = 0.61), and says so.
TEST(ModeSelection, CoverageTakesWhereTheMassIsNotTheBestScore) {
  std::vector<ModeCandidate> goals = {
      {0.0, Eigen::Vector2d(0.0, 0.0), false},     // the best goal
      {-0.5, Eigen::Vector2d(20.0, 8.0), false},   // lone
      {-1.0, Eigen::Vector2d(20.0, -8.0), false},  // cluster
      {-1.0, Eigen::Vector2d(20.5, -8.0), false}, {-1.0, Eigen::Vector2d(20.0, -7.5), false},
  };
  const SelectedModes greedy = SelectModes(goals, 2, 2.0, ModeSelection::kGreedy);
  const SelectedModes cover = SelectModes(goals, 2, 2.0, ModeSelection::kCoverage, 1.0);
  ASSERT_EQ(greedy.goals.size(), 2u);
  ASSERT_EQ(cover.goals.size(), 2u);
  EXPECT_EQ(greedy.goals[1], 1);
  EXPECT_DOUBLE_EQ(goals[cover.goals[1]].end.y(), -8.0);
  ASSERT_EQ(cover.covered_mass.size(), 2u);
  EXPECT_NEAR(cover.covered_mass[0], 1.0, 1e-12);
  EXPECT_NEAR(cover.covered_mass[1], 3.0 * std::exp(-1.0), 1e-12);
}

// A goal stands for a metre of path, so a disc of 2 m holds the goals within 1.5 m whole:
// around the likely place the modes tile the path without gaps. Counting every goal
// within 2 m would space them 5 m apart, with a metre between neighbouring discs that
// none holds.
TEST(ModeSelection, CoverageTilesAPathWithoutGaps) {
  std::vector<ModeCandidate> goals;
  AddLine(0.0, 0.0, 60.0, 30.0, 8.0, 0.0, &goals);
  const SelectedModes m = SelectModes(goals, 5, 2.0, ModeSelection::kCoverage, 1.0);
  ASSERT_EQ(m.goals.size(), 5u);
  double lo = 1e9, hi = -1e9;
  for (int c : m.goals) lo = std::min(lo, goals[c].end.x()), hi = std::max(hi, goals[c].end.x());
  EXPECT_GE(hi - lo, 12.0 - 1e-9);  // five discs, at least 3 m of path each
  for (double x = lo; x <= hi; x += 0.25)
    EXPECT_TRUE(Covers(goals, m.goals, Eigen::Vector2d(x, 0.0), 2.0)) << "gap at x = " << x;
}

// Two mirror-image goals hold equal mass; a far boundary's tail takes a millionth of it
// from one or the other. Which one becomes the mode must not turn on that: the same
// one is taken either way. A tenth of all the mass does decide.
TEST(ModeSelection, CoverageIsNotDecidedByANegligibleMassDifference) {
  auto second_mode_y = [](double left_delta) {
    std::vector<ModeCandidate> goals = {
        {0.0, Eigen::Vector2d(20.0, 0.0), false},                // the best goal
        {-1.0 + left_delta, Eigen::Vector2d(18.0, 5.0), false},  // left arc
        {-1.0, Eigen::Vector2d(18.0, -5.0), false},              // right arc
    };
    const SelectedModes m = SelectModes(goals, 2, 2.0, ModeSelection::kCoverage, 1.0);
    EXPECT_EQ(m.goals.size(), 2u);
    return m.goals.size() == 2 ? goals[m.goals[1]].end.y() : 0.0;
  };
  EXPECT_DOUBLE_EQ(second_mode_y(-1e-6), second_mode_y(1e-6));
  EXPECT_DOUBLE_EQ(second_mode_y(0.3), 5.0);
  EXPECT_DOUBLE_EQ(second_mode_y(-0.3), -5.0);
}

// Two places 0.3 m apart cover the same (each disc holds both goals): an unlikely lane
// goal first in the sites' order and a likely kinematic goal. Coverage decides the stretch
// the mode holds; the mode sits where that stretch's mass is, on the likely goal.
TEST(ModeSelection, CoverageCentresAModeOnTheMassItHolds) {
  const std::vector<ModeCandidate> goals = {
      {0.0, Eigen::Vector2d(0.0, 0.0), false},    // the best goal, far off
      {-6.0, Eigen::Vector2d(19.8, 0.0), false},  // unlikely
      {-1.0, Eigen::Vector2d(20.1, 0.0), false},  // likely
  };
  const SelectedModes m = SelectModes(goals, 2, 2.0, ModeSelection::kCoverage, 1.0);
  ASSERT_EQ(m.goals.size(), 2u);
  EXPECT_EQ(m.goals[1], 2);
  ASSERT_EQ(m.covered_mass.size(), 2u);
  EXPECT_NEAR(m.covered_mass[1], std::exp(-1.0) + std::exp(-6.0), 1e-12);
}

// The mode moves at most half a spacing from the disc coverage chose, so that all the disc
// holds stays within the radius: a likely goal 1.2 m from the disc's centre, inside the
// disc, does not pull the mode onto itself.
TEST(ModeSelection, ACentredModeStaysWithinHalfASpacingOfItsDisc) {
  // The disc at x = 20 holds all four goals and the most mass; their centre of mass lies at
  // x = 20.9, nearest the goals ahead, which would leave the one 1.2 m behind 2.4 m out.
  const std::vector<ModeCandidate> goals = {
      {2.0, Eigen::Vector2d(0.0, 0.0), false},     // the best goal, far off
      {-1.0, Eigen::Vector2d(20.0, 0.0), false},   // the disc's centre
      {-1.0, Eigen::Vector2d(18.8, 0.0), false},   // 1.2 m behind
      {-1.0, Eigen::Vector2d(21.2, 0.0), false},   // 1.2 m ahead
      {1.0, Eigen::Vector2d(21.25, 0.05), false},  // the likeliest, next to the one ahead
  };
  const SelectedModes m = SelectModes(goals, 2, 2.0, ModeSelection::kCoverage, 1.0);
  ASSERT_EQ(m.goals.size(), 2u);
  for (const ModeCandidate& g : goals)
    if (g.end.x() > 10.0) {
      EXPECT_LE((g.end - goals[m.goals[1]].end).norm(), 2.0 + 1e-9)
          << "the goal at x = " << g.end.x() << " left outside the mode's radius";
    }
}

// Whatever the goals, no goal becomes two modes: a mode centred on its mass never lands on
// a site that already holds one (random clusters of goals 0.25-1 m apart, fixed seed).
TEST(ModeSelection, CoverageNeverGivesOneGoalTwoModes) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int trial = 0; trial < 2000; ++trial) {
    std::vector<ModeCandidate> goals;
    const int clusters = 1 + trial % 4;
    for (int c = 0; c < clusters; ++c) {
      const Eigen::Vector2d at(20.0 * u(rng), 6.0 * u(rng) - 3.0);
      for (int k = 0; k < 12; ++k)
        goals.push_back({-4.0 * u(rng), at + Eigen::Vector2d(4.0 * u(rng), 1.5 * u(rng)), false});
    }
    const SelectedModes m = SelectModes(goals, 6, 2.0, ModeSelection::kCoverage, 1.0);
    std::vector<int> sorted = m.goals;
    std::sort(sorted.begin(), sorted.end());
    EXPECT_TRUE(std::adjacent_find(sorted.begin(), sorted.end()) == sorted.end())
        << "trial " << trial << " " << ::testing::PrintToString(m.goals);
  }
}

TEST(ModeSelection, FewerGoalsThanModesGivesEveryGoalOnce) {
  std::vector<ModeCandidate> goals;
  AddLine(0.0, 0.0, 2.0, 1.0, 3.0, 0.0, &goals);
  for (ModeSelection how : {ModeSelection::kGreedy, ModeSelection::kCoverage}) {
    const SelectedModes m = SelectModes(goals, 6, 2.0, how, 1.0);
    EXPECT_EQ(m.goals.size(), 3u);
    if (how == ModeSelection::kCoverage) {
      EXPECT_EQ(m.covered_mass.size(), 3u);
    }
  }
  EXPECT_TRUE(SelectModes({}, 6, 2.0, ModeSelection::kCoverage, 1.0).goals.empty());
}

}  // namespace
}  // namespace mapunc::prediction
