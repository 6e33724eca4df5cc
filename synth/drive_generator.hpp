// `mapunc synth`: generates a complete drive (tables, images, map expansion,
// basemap and ground-truth motion) in the nuScenes v1.0 layout.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "synth/realism.hpp"
#include "synth/renderer.hpp"

namespace mapunc::synth {

struct SynthOptions {
  std::string out_dir;
  uint64_t seed = 1;
  int scenes = 6;
  double duration_s = 20.0;
  std::vector<Condition> conditions = {Condition::kDay, Condition::kNight, Condition::kRain};
  int threads = 2;  // fixed partition: image i goes to thread i % threads
  std::string version = "v1.0-synth";
  std::string location = "synth-city";
  double density = 1.0;  // agent density multiplier
  int jpeg_quality = 85;
  bool write_images = true;  // false: tables and map only (fast tests of the layout)
  // The failure modes of real frames (realism.hpp); the defaults give the plain world.
  RealismOptions realism;
  // When set: for the first scene of each condition, a 3x2 sheet of the six
  // cameras at the scene's middle keyframe is written to <prefix>_<condition>.jpg.
  std::string contact_sheet_prefix;
};

/// Options of a named preset ("default": the drive the main job uses; "realistic": the same
/// drive with the failure modes of real frames, RealisticAmounts()).
/// Throws std::invalid_argument for an unknown name.
SynthOptions PresetOptions(const std::string& name);

/// Parses "day,night,rain". Throws std::invalid_argument on unknown words.
std::vector<Condition> ParseConditions(const std::string& list);

struct SynthSummary {
  int scenes = 0, keyframes = 0, sweeps = 0, images = 0;
  int agents = 0, annotations = 0, instances = 0;
  int day = 0, night = 0, rain = 0;
  double world_s = 0.0, render_s = 0.0, tables_s = 0.0, total_s = 0.0;
};

/// Generates the drive. Throws std::runtime_error on I/O failure.
SynthSummary GenerateDrive(const SynthOptions& options);

}  // namespace mapunc::synth
