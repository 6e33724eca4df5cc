// The ego's body moves on its suspension: it pitches when braking and
// accelerating, rolls in bends and over camber, and rises and sinks over the
// road's bumps. The cameras move with it while the recorded calibration does
// not, so ground seen far away lands metres from where a flat-ground
// projection with the nominal rig puts it. Real drives have this (nuScenes
// records the pitch and roll in its ego poses, and so does the generator);
// the generator draws it so that the mapper can be measured against it
// (docs/synth.md, "Body motion").
#pragma once

#include <Eigen/Geometry>
#include <cstdint>

namespace mapunc::synth {

/// The body's offset from its rest pose on flat ground (ego frame).
struct BodyPose {
  double pitch_rad = 0.0;  // about the ego's y axis (positive: nose down)
  double roll_rad = 0.0;   // about the ego's x axis
  double heave_m = 0.0;    // up

  /// The body's rotation in the ego frame: roll after pitch.
  Eigen::Quaterniond Rotation() const {
    return Eigen::Quaterniond(Eigen::AngleAxisd(roll_rad, Eigen::Vector3d::UnitX()) *
                              Eigen::AngleAxisd(pitch_rad, Eigen::Vector3d::UnitY()));
  }
};

/// A smooth, deterministic body motion: each of pitch, roll and heave is a
/// sum of three sinusoids (0.3-2 Hz, the band of a car's body modes and of
/// the driver's speed changes) with phases and frequencies drawn per scene
/// from `seed`, scaled so that its standard deviation over time is the given
/// sigma. All sigmas 0: no motion.
class BodyMotion {
 public:
  BodyMotion(double pitch_sigma_rad, double roll_sigma_rad, double heave_sigma_m, uint64_t seed);
  BodyPose At(double t_s) const;

 private:
  struct Wave {
    double amplitude, omega, phase;
  };
  Wave waves_[3][3];
};

}  // namespace mapunc::synth
