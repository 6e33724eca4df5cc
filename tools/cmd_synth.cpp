// `mapunc synth`: writes a generated six-camera drive in the nuScenes v1.0 layout.
#include <cstdio>
#include <stdexcept>
#include <string>

#include "common/args.hpp"
#include "synth/drive_generator.hpp"
#include "tools/command_registry.hpp"

namespace {

constexpr const char* kHelp =
    "usage: mapunc synth --out DIR [--seed N] [--scenes K] [--duration-s T]\n"
    "                    [--conditions day,night,rain] [--preset default] [--threads N]\n"
    "\n"
    "Generates a deterministic drive: procedural roads, traffic and pedestrians seen by\n"
    "six nuScenes-calibrated cameras, written as a nuScenes v1.0 dataroot:\n"
    "  DIR/v1.0-synth/*.json     the 13 tables\n"
    "  DIR/samples/CAM_*/        keyframe images (2 Hz), DIR/sweeps/CAM_*/ the other 12 Hz frames\n"
    "  DIR/maps/expansion/*.json vector map (map-expansion schema), DIR/maps/*.png basemap\n"
    "  DIR/mapunc_truth/*.json   true 10 Hz motion of the ego and every agent\n"
    "\n"
    "  --out DIR          output directory (created)\n"
    "  --seed N           random seed (default 1); same seed and options, same bytes\n"
    "  --scenes K         number of scenes (default 6)\n"
    "  --duration-s T     seconds per scene (default 20; keyframes at 2 Hz)\n"
    "  --conditions L     comma list cycled over the scenes (default day,night,rain)\n"
    "  --preset NAME      'default': the main drive (6 x 15 s, day/night/rain); 'realistic': the\n"
    "                     same drive with the failure modes of real frames; flags override it\n"
    "  --threads N        rendering threads (default 2; output does not depend on it)\n"
    "  --no-images        tables and map only\n"
    "  --contact-sheets P write the six cameras of each condition's first scene to "
    "P_<condition>.jpg\n"
    "\n"
    "Failure modes of real frames (docs/synth.md; 0 and the plain shares: the plain world):\n"
    "  --shadows F          [0, 1] trees along the kerbs (12 per 100 m at 1) and building shadows\n"
    "  --paint-wear F       [0, 1] mean share of the paint's contrast worn away\n"
    "  --repairs F          asphalt patches and sealed cracks per 100 m of road side\n"
    "  --unpainted-edges F  [0, 1] share of road sides with a flush kerb and a dark verge\n"
    "  --striped-kerbs F    [0, 1] share of road sides with black-and-white painted kerb stones\n"
    "  --short-dashes F     [0, 1] share of dashed lane lines painted in 1-2 m dashes\n"
    "  --ladder-crossings F [0, 1] share of crossings painted as ladders (rails and rungs)\n"
    "  --car-parks F        [0, 1] chance a road side piece opens onto a car park\n"
    "  --parked-fill F      [0, 1] share of parking bays taken (plain: 0.55)\n"
    "  --parking-shoulders F  [0, 1] least chance of a parking shoulder per road side (plain: 0)\n"
    "  --trucks F, --buses F  shares of moving vehicles (plain: 0.08, 0.04)\n"
    "  --parked-vans F      share of parked vehicles that are vans (plain: 0.15)\n"
    "  --exposure-ev F      per-camera exposure 2^u, u uniform in [-F, F] stops\n"
    "  --white-balance F    per-camera blue and red gains 1 + u, u uniform in [-F, F]\n"
    "  --boot-lid F         [0, 0.3] share of CAM_BACK's height the ego's boot lid covers\n"
    "  --body-pitch-deg F   [0, 2] sigma of the body's pitch and roll (the rig moves with it)\n"
    "  --body-heave-m F     [0, 0.1] sigma of the body's rise and fall\n";

int RunSynth(int argc, char** argv) {
  mapunc::Args args(argc, argv, {"out",           "seed",
                                 "scenes",        "duration-s",
                                 "conditions",    "preset",
                                 "threads",       "contact-sheets",
                                 "shadows",       "paint-wear",
                                 "repairs",       "unpainted-edges",
                                 "striped-kerbs", "car-parks",
                                 "parked-fill",   "parking-shoulders",
                                 "trucks",        "buses",
                                 "parked-vans",   "exposure-ev",
                                 "white-balance", "boot-lid",
                                 "short-dashes",  "body-pitch-deg",
                                 "body-heave-m",  "ladder-crossings"},
                    {"no-images"});
  if (args.Help()) {
    std::fputs(kHelp, stdout);
    return 0;
  }
  mapunc::synth::SynthOptions opt;
  if (args.Has("preset")) opt = mapunc::synth::PresetOptions(args.Get("preset"));
  opt.out_dir = args.Required("out");
  const int seed = args.Int("seed", static_cast<int>(opt.seed));
  if (seed < 0) throw mapunc::ArgError("--seed must be >= 0");
  opt.seed = static_cast<uint64_t>(seed);
  opt.scenes = args.Int("scenes", opt.scenes);
  opt.duration_s = args.Double("duration-s", opt.duration_s);
  if (args.Has("conditions"))
    opt.conditions = mapunc::synth::ParseConditions(args.Get("conditions"));
  opt.threads = args.Int("threads", opt.threads);
  if (opt.threads < 1 || opt.threads > 64) throw mapunc::ArgError("--threads must be in [1, 64]");
  opt.write_images = !args.Has("no-images");
  opt.contact_sheet_prefix = args.Get("contact-sheets");
  mapunc::synth::RealismOptions& r = opt.realism;
  r.shadows = args.Double("shadows", r.shadows);
  r.paint_wear = args.Double("paint-wear", r.paint_wear);
  r.repairs = args.Double("repairs", r.repairs);
  r.unpainted_edges = args.Double("unpainted-edges", r.unpainted_edges);
  r.striped_kerbs = args.Double("striped-kerbs", r.striped_kerbs);
  r.short_dashes = args.Double("short-dashes", r.short_dashes);
  r.ladder_crossings = args.Double("ladder-crossings", r.ladder_crossings);
  r.car_parks = args.Double("car-parks", r.car_parks);
  r.parked_fill = args.Double("parked-fill", r.parked_fill);
  r.parking_shoulders = args.Double("parking-shoulders", r.parking_shoulders);
  r.truck_share = args.Double("trucks", r.truck_share);
  r.bus_share = args.Double("buses", r.bus_share);
  r.parked_large = args.Double("parked-vans", r.parked_large);
  r.exposure_ev = args.Double("exposure-ev", r.exposure_ev);
  r.white_balance = args.Double("white-balance", r.white_balance);
  r.boot_lid = args.Double("boot-lid", r.boot_lid);
  r.body_pitch_deg = args.Double("body-pitch-deg", r.body_pitch_deg);
  r.body_heave_m = args.Double("body-heave-m", r.body_heave_m);
  try {
    r.Validate();
  } catch (const std::invalid_argument& e) {
    throw mapunc::ArgError(e.what());
  }
  const auto s = mapunc::synth::GenerateDrive(opt);
  std::printf(
      "synth: %s  scenes=%d (day=%d night=%d rain=%d) keyframes=%d sweeps=%d images=%d agents=%d "
      "instances=%d annotations=%d\n",
      opt.out_dir.c_str(), s.scenes, s.day, s.night, s.rain, s.keyframes, s.sweeps, s.images,
      s.agents, s.instances, s.annotations);
  std::printf(
      "synth: time world+traffic=%.2fs tables+map=%.2fs render=%.2fs total=%.2fs (%.1f "
      "ms/keyframe)\n",
      s.world_s, s.tables_s, s.render_s, s.total_s,
      s.keyframes ? 1000.0 * s.total_s / s.keyframes : 0.0);
  return 0;
}

mapunc::tools::RegisterCommand reg("synth", "generate a six-camera drive in the nuScenes layout",
                                   RunSynth);

}  // namespace
