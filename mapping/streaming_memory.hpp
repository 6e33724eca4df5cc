// Streaming memory (in the spirit of StreamMapNet): the previous map, kept in
// the global frame, is warped into the current ego frame (means moved,
// covariances rotated R^T Sigma R, process noise added for the ego-motion
// error) and fused with the current detections:
//  * a current element matched to a remembered one of the same class fuses
//    each vertex's offset along the line normal with the remembered line by
//    inverse variance, the remembered variance first inflated by 1 / (1 - rho)
//    because errors of consecutive frames are correlated (same cameras, same
//    ground); the along-line variance is kept from the current frame;
//  * a remembered element not seen this frame is carried (score decaying, b
//    growing with the process noise) for up to max_unseen_frames while it lies
//    inside the range, then forgotten.
// So elements seen repeatedly become surer; elements seen once stay unsure.
#pragma once

#include <cstdint>
#include <vector>

#include "common/geometry.hpp"
#include "mapping/mapper_options.hpp"
#include "mapping/vectorization.hpp"

namespace mapunc::mapping {

class StreamingMemory {
 public:
  StreamingMemory(const StreamingOptions& streaming, const UncertaintyOptions& uncertainty,
                  double range_x_m, double range_y_m);

  /// Fuses `current` (ego frame at `ego_pose`) with the memory, assigns ids,
  /// updates the memory and returns the elements to publish (ego frame).
  std::vector<VectorElement> Fuse(std::vector<VectorElement> current, const Pose2& ego_pose);
  void Reset();
  size_t size() const { return memory_.size(); }

 private:
  struct Remembered {
    VectorElement global;  // vertices and covariances in the global frame
    int unseen = 0;
    int observations = 1;
  };
  StreamingOptions opt_;
  UncertaintyOptions unc_;
  double range_x_m_, range_y_m_;
  std::vector<Remembered> memory_;
  uint32_t next_id_ = 1;
};

/// The element moved between frames: means by `transform` (child-to-parent),
/// covariances rotated by its yaw.
VectorElement TransformElement(const VectorElement& e, const Pose2& transform);

}  // namespace mapunc::mapping
