// 10 Hz ego state and agent tracks from a recorded scene, as trajdata prepares
// nuScenes for prediction: annotations exist only at the 2 Hz keyframes, so
// each instance's track is interpolated between its keyframes and the ego
// state comes from the dense ego_pose records.
//
// Agents (per instance, between its first and last annotation; a track exists
// exactly on the ticks within that span — it appears and disappears where its
// instance does; an annotation gap longer than max_gap_s (an instance out of
// sight for a while) splits the track, which is absent during the gap rather
// than interpolated across it):
//   * kCubicHermite (default): position is a cubic Hermite spline through the
//     keyframe positions; the tangent at each key is the derivative of the
//     quadratic through it and its neighbours (a central difference for even
//     spacing, second-order one-sided at the ends; a straight line for a
//     two-key track). Velocity is the spline's derivative, so position and
//     velocity are consistent by construction.
//   * kLinear (trajdata's choice): linear interpolation of position; velocity by
//     central differences of the 10 Hz interpolated positions (np.gradient).
//   Yaw in both: linear interpolation by the shortest arc between keyframes.
//   Size: the box size of the nearest keyframe (boxes are rigid per instance).
//   Ticks: t0 + k * 100 ms from the scene's first keyframe through its last.
// Ego: pose interpolated from the ego_pose records (translation linear,
// rotation slerp); velocity and yaw rate by central differences of that pose
// over +-50 ms, acceleration by central differences of velocity over +-50 ms
// (one-sided at the scene ends).
// The measured error against a generated drive's true motion is in docs/drive.md.
#pragma once

#include <cstdint>
#include <vector>

#include "common/agent_types.hpp"
#include "drive/nuscenes_drive.hpp"

namespace mapunc::drive {

enum class InterpolationMethod { kCubicHermite, kLinear };

struct ResampleOptions {
  double rate_hz = 10.0;
  InterpolationMethod method = InterpolationMethod::kCubicHermite;
  double diff_half_window_s = 0.05;  // half window of the ego's central differences
  double max_gap_s = 1.0;            // keyframes further apart split a track: absent in between
};

class TrackResampler {
 public:
  explicit TrackResampler(const SceneInfo& scene,
                          const ResampleOptions& options = ResampleOptions());

  /// The tick times (ns): first keyframe, then every 1 / rate_hz through the last keyframe.
  const std::vector<int64_t>& TickStamps() const { return ticks_; }

  /// Agents present at an arbitrary time t (a track exists at t when its
  /// instance's first annotation <= t <= last annotation).
  TrackedObjects TracksAt(int64_t t_ns) const;
  /// Ego state at an arbitrary time t.
  EgoState EgoAt(int64_t t_ns) const;

 private:
  struct Key {
    int64_t t_ns;
    Eigen::Vector3d p;
    double yaw;
    Eigen::Vector3d size_wlh;
  };
  struct Track {
    uint32_t id;
    AgentClass cls;
    std::vector<Key> keys;                  // ascending time
    std::vector<Eigen::Vector3d> tangents;  // dp/dt at each key (m/s), Hermite only
  };
  AgentState StateOf(const Track& track, int64_t t_ns) const;
  Eigen::Vector3d PositionOf(const Track& track, int64_t t_ns) const;

  const SceneInfo* scene_;
  ResampleOptions options_;
  std::vector<int64_t> ticks_;
  std::vector<Track> tracks_;
};

}  // namespace mapunc::drive
