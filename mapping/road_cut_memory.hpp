// Road-piece cuts remembered over frames, in the global frame. A road piece
// ends at a fixed place on the ground, so a true cut is found again frame
// after frame, while one made by a dash that a car hid or the distance blurred
// is found once (docs/mapper.md has how often, on the dev drives). Each remembered cut carries
// evidence that decays per frame it lies in the range and grows by one per frame that finds it; the
// cuts made are those whose evidence is high enough, found this frame or not. Every finding counts,
// also one seen on a single line that a frame alone would not make (the repetition is the better
// corroboration).
#pragma once

#include <vector>

#include "common/geometry.hpp"
#include "mapping/element_extraction.hpp"
#include "mapping/mapper_options.hpp"

namespace mapunc::mapping {

class RoadCutMemory {
 public:
  RoadCutMemory(const StreamingOptions& options, double range_x_m, double range_y_m);

  /// Takes the cuts found in the frame at `ego_pose` (ego frame) and returns
  /// the cuts to make (ego frame).
  std::vector<RoadCut> Update(const std::vector<RoadCut>& found, const Pose2& ego_pose);
  void Reset() { cuts_.clear(); }
  size_t size() const { return cuts_.size(); }

 private:
  struct Remembered {
    Eigen::Vector2d point;  // global frame
    Eigen::Vector2d dir;    // global frame, unit
    double evidence = 0.0;
    double weight = 0.0;  // how many findings the position is averaged over (capped)
  };
  double decay_, min_evidence_, match_m_;
  double half_x_, half_y_;
  std::vector<Remembered> cuts_;
};

}  // namespace mapunc::mapping
