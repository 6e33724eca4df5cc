// A true map corrupted with known, seeded errors, and the b an oracle would give it: the
// input of the experiment's perturbed rows, which ask "can the predictor use b?" apart from
// "is the mapper's b good?". Per element (in the map's ego frame):
//   * a scale s drawn log-uniformly in [scale_min_m, scale_max_m];
//   * a shift (Laplace(0, s) per axis) and a rotation about the element's centre
//     (Laplace(0, s / rotation_arm_m) radians);
//   * dropped with probability drop_rate;
//   * with probability false_line_rate, a false copy of the same class beside it: moved
//     along its normal by an offset drawn in [false_offset_min_m, false_offset_max_m] (either
//     side), with a shift and rotation of its own;
//   * a boundary is cut short with probability boundary_cut_rate: a fraction drawn in
//     [cut_keep_min, cut_keep_max] of its length is kept, from one end.
// Oracle b of a vertex at (rx, ry) from its element's centre: the Laplace scale with the
// standard deviation of the error drawn there, b_x = s sqrt(1 + (ry / arm)^2), b_y = s sqrt(1 +
// (rx / arm)^2) (shift and rotation independent); a false line adds its offset,
// b = hypot(offset, that). Scores and class probabilities are kept. Deterministic in
// (options.seed, stream).
#pragma once

#include <cstdint>

#include "common/config_reader.hpp"
#include "common/map_types.hpp"

namespace mapunc::prediction {

struct MapPerturbationOptions {
  uint64_t seed{};
  // Independent perturbations of every tick, pooled by the perturbed rows: one draw's
  // oracle-against-no-b difference swings by more than the effect it measures.
  int draws{};
  double scale_min_m{};
  double scale_max_m{};
  double rotation_arm_m{};
  double drop_rate{};
  double false_line_rate{};
  double false_offset_min_m{};
  double false_offset_max_m{};
  double boundary_cut_rate{};
  double cut_keep_min{};
  double cut_keep_max{};
};

/// Reads every key of a `perturbation:` mapping; throws ConfigError naming the key.
MapPerturbationOptions ParseMapPerturbationOptions(ConfigReader cfg);

struct PerturbationCounts {
  int elements = 0, dropped = 0, false_lines = 0, cut = 0;
};

/// The stream of draw `draw` (0-based) of a tick whose own stream is `tick_stream`; draw 0
/// is the tick's stream itself.
inline uint64_t DrawStream(uint64_t tick_stream, int draw) {
  return tick_stream + static_cast<uint64_t>(draw) * 0x9E3779B97F4A7C15ull;
}

/// The true map `truth` perturbed; every vertex's b is the oracle scale of its error.
/// `stream` selects an independent draw (the experiment passes the tick's stamp).
VectorMap PerturbMap(const VectorMap& truth, const MapPerturbationOptions& options, uint64_t stream,
                     PerturbationCounts* counts = nullptr);

}  // namespace mapunc::prediction
