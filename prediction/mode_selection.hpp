// Which goals become the modes: greedy non-maximum suppression by score, or the goals
// whose discs cover the most probability (the decision that minimises the miss rate of
// the best mode under the goals' own distribution).
#pragma once

#include <Eigen/Core>
#include <vector>

namespace mapunc::prediction {

struct ModeCandidate {
  double score = 0.0;     // unnormalised log-probability of the goal
  Eigen::Vector2d end;    // where it ends (agent frame)
  bool off_road = false;  // its path surely leaves the road: only used to fill up
};

enum class ModeSelection { kGreedy, kCoverage };

/// The name `modes.selection` spells it with: "greedy", "coverage".
inline const char* ModeSelectionName(ModeSelection how) {
  return how == ModeSelection::kCoverage ? "coverage" : "greedy";
}

struct SelectedModes {
  std::vector<int> goals;            // indices into the candidates, best first
  std::vector<double> covered_mass;  // kCoverage: softmax weight each mode adds (else empty)
};

/// Picks up to `num_modes` goals (fewer only if there are fewer candidates).
/// kGreedy: the best goal farther than `radius_m` from every chosen one (inclusive), among
/// goals on the road; then the best remaining ones regardless of distance and road.
/// kCoverage: the best goal first (the most likely place); then each next one the goal on
/// the road whose disc of `radius_m` adds the most softmax weight that no chosen disc holds
/// yet (a goal stands for `goal_spacing_m` of its path, so a disc holds the goals within
/// `radius_m` less half a spacing); when no weight is left, as kGreedy. A miss is the
/// truth farther than the radius from every mode, so this is, greedily, the set with the
/// fewest misses under the goals' own distribution: only as good as that distribution.
SelectedModes SelectModes(const std::vector<ModeCandidate>& goals, int num_modes, double radius_m,
                          ModeSelection how, double goal_spacing_m = 0.0);

}  // namespace mapunc::prediction
