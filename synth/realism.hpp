// The failure modes of real camera frames, as options of the generator: what
// real nuScenes keyframes show and the plain generated world does not (shadows
// of trees and buildings across the road, worn paint and asphalt repairs,
// kerbs without paint and road edges that are only a change of material, car
// parks without lane lines, dense kerb-side parking, many large vehicles,
// exposure and white balance that differ camera to camera, the ego's own boot
// lid in the rear camera, painted kerb stones, short lane-line dashes, ladder crossings). All
// amounts 0 (and the traffic shares at the plain world's values) give the plain world, byte for
// byte. docs/synth.md describes each and the presets.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "synth/rng.hpp"
#include "synth/road_world.hpp"

namespace mapunc::synth {

struct RealismOptions {
  double shadows = 0.0;          // [0, 1]: trees along the kerbs (12 per 100 m of road side at 1)
                                 // and every building casting its sun shadow (when > 0)
  double paint_wear = 0.0;       // [0, 1]: mean share of the paint's contrast worn away
  double repairs = 0.0;          // asphalt patches and sealed cracks per 100 m of road side
  double unpainted_edges = 0.0;  // [0, 1]: share of road sides with a flush kerb and a verge
                                 // (gravel, dry grass, pavement) as dark as the asphalt
  double striped_kerbs = 0.0;    // [0, 1]: share of road sides whose kerb stones are painted in
                                 // alternating black and white blocks (as along Singapore's roads)
  double short_dashes = 0.0;     // [0, 1]: share of dashed lane lines (per road piece) painted
                                 // in short dashes, 1-2 m with gaps 1.5-3x as long (3 m / 6 m else)
  double ladder_crossings = 0.0;   // [0, 1]: share of crossings painted as ladders, as Boston's
                                   // are: two rails across the road joined by thin rungs
  double car_parks = 0.0;          // [0, 1]: chance that a road side piece opens onto a car park
  double parked_fill = 0.55;       // [0, 1]: share of kerb-side and car-park bays taken
  double parking_shoulders = 0.0;  // [0, 1]: least chance of a parking shoulder per road side
  double truck_share = 0.08;       // [0, 1]: share of moving vehicles that are trucks
  double bus_share = 0.04;         // [0, 1]: share of moving vehicles that are buses
  double parked_large = 0.15;      // [0, 1]: share of parked vehicles that are vans
  double exposure_ev = 0.0;        // per-camera exposure gain 2^u, u uniform in [-ev, ev]
  double white_balance = 0.0;      // per-camera blue and red gains 1 + u, u in [-wb, wb]
  double boot_lid = 0.0;           // [0, 0.3]: share of CAM_BACK's height the ego's own boot
                                   // lid covers at its centre (own_vehicle.hpp)
  double body_pitch_deg = 0.0;     // [0, 2]: sigma of the body's pitch and roll on its
                                   // suspension; the rig moves, its calibration does not
  double body_heave_m = 0.0;       // [0, 0.1]: sigma of the body's rise and fall (body_motion.hpp)

  /// Throws std::invalid_argument naming the first value out of range.
  void Validate() const;
};

/// The generator's "realistic" amounts (docs/synth.md says how they were chosen).
RealismOptions RealisticAmounts();

/// Adds trees, shadows, ground materials, repairs and car parks to a plain world, from its
/// own random stream (the plain parts of the world stay as they are).
void ApplyRealism(World& world, const RealismOptions& options, Rng& rng);

/// Per-camera gains [b, g, r] of one scene: exposure 2^u times white balance. All 1 when both
/// amounts are 0.
std::vector<std::array<double, 3>> CameraGains(const RealismOptions& options, Rng& rng,
                                               int cameras);

/// The direction towards the sun that casts the ground shadows (unit, world frame): the
/// azimuth of the faces' light (solids.cpp), 35 degrees high (a morning or afternoon sun,
/// whose shadows reach across a lane as on the real frames).
Eigen::Vector3d ShadowSunDirection();

}  // namespace mapunc::synth
