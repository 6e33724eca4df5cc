#include "bridge/bridge_options.hpp"

#include <stdexcept>

#include "drive/nuscenes_drive.hpp"

namespace mapunc::bridge {

BridgeOptions ParseBridgeOptions(ConfigReader& root) {
  BridgeOptions o;
  ConfigReader b = root.Child("bridge");
  o.dataroot = b.String("dataroot");
  o.version = b.String("version");
  o.scenes = b.StringList("scenes");
  o.rate = b.Double("rate", 0.0, 1000.0);
  o.loop = b.Bool("loop");
  {
    ConfigReader l = b.Child("lockstep");
    o.lockstep.enabled = l.Bool("enabled");
    o.lockstep.topic = l.Enum("topic", {"mapunc/predictions", "mapunc/map"});
    o.lockstep.timeout_s = l.Double("timeout_s", 0.01, 600.0);
  }
  o.encoding = b.Enum("image_encoding", {"jpeg", "bgr8"}) == "bgr8" ? ImageEncoding::kBgr8
                                                                    : ImageEncoding::kJpeg;
  o.map_source = b.Enum("map_source", {"none", "ground_truth"}) == "ground_truth"
                     ? MapSource::kGroundTruth
                     : MapSource::kNone;
  {
    ConfigReader g = b.Child("ground_truth");
    o.ground_truth.range_x_m = g.Double("range_x_m", 1.0, 500.0);
    o.ground_truth.range_y_m = g.Double("range_y_m", 1.0, 500.0);
    o.ground_truth.num_vertices = g.Int("num_vertices", 2, 100);
    o.ground_truth.include_centerline = g.Bool("include_centerline");
    o.ground_truth.centerline_resolution_m = g.Double("centerline_resolution_m", 0.05, 10.0);
  }
  {
    ConfigReader t = b.Child("tracks");
    o.resample.rate_hz = t.Double("rate_hz", 0.5, 100.0);
    o.resample.method = t.Enum("interpolation", {"cubic_hermite", "linear"}) == "linear"
                            ? drive::InterpolationMethod::kLinear
                            : drive::InterpolationMethod::kCubicHermite;
    o.resample.max_gap_s = t.Double("max_gap_s", 0.1, 60.0);
  }
  {
    const std::string p = b.Enum("progress", {"auto", "bar", "log", "off"});
    o.progress = p == "bar"   ? ProgressMode::kBar
                 : p == "log" ? ProgressMode::kLog
                 : p == "off" ? ProgressMode::kOff
                              : ProgressMode::kAuto;
  }
  o.log_interval_s = b.Double("log_interval_s", 0.1, 3600.0);
  o.wait_for_subscribers_s = b.Double("wait_for_subscribers_s", 0.0, 600.0);
  o.health_period_s = b.Double("health_period_s", 0.1, 60.0);
  o.rig_period_s = b.Double("rig_period_s", 0.0, 3600.0);
  o.dds = dds::ParseDdsOptions(root.Child("dds"));
  o.dds.security_identity = "bridge";  // its grant in dds/security_grants.cpp
  root.Finish();
  if (o.map_source == MapSource::kGroundTruth && o.lockstep.topic == "mapunc/map")
    throw b.Error("lockstep.topic",
                  "mapunc/map cannot be the lockstep answer while the bridge publishes the "
                  "ground-truth map there (map_source: ground_truth); use mapunc/predictions");
  return o;
}

const std::vector<std::string>& BridgeValueFlags() {
  static const std::vector<std::string> f = [] {
    std::vector<std::string> v = {"config", "dataroot",     "version",      "scene",
                                  "rate",   "summary-json", "fault-control"};
    v.insert(v.end(), dds::kDdsValueFlags.begin(), dds::kDdsValueFlags.end());
    return v;
  }();
  return f;
}

const std::vector<std::string>& BridgeBoolFlags() {
  static const std::vector<std::string> f = {"lockstep", "loop", "start-on-signal"};
  return f;
}

void ApplyBridgeArgs(BridgeOptions& o, const Args& args) {
  if (args.Has("dataroot")) o.dataroot = args.Get("dataroot");
  if (args.Has("version")) o.version = args.Get("version");
  if (args.Has("scene")) o.scenes = args.All("scene");
  if (args.Has("rate")) {
    o.rate = args.Double("rate", o.rate);
    if (!(o.rate >= 0.0 && o.rate <= 1000.0)) throw ArgError("--rate must be in [0, 1000]");
  }
  if (args.Has("lockstep")) o.lockstep.enabled = true;
  if (args.Has("loop")) o.loop = true;
  if (args.Has("summary-json")) o.summary_json = args.Get("summary-json");
  if (args.Has("fault-control")) o.fault_control = args.Get("fault-control");
  if (args.Has("start-on-signal")) o.start_on_signal = true;
  dds::ApplyDdsArgs(o.dds, args);
}

std::string ResolveVersion(const std::string& dataroot, const std::string& version) {
  return version == "auto" ? drive::FindTableVersion(dataroot) : version;
}

std::string BridgeUsage() {
  return "usage: mapunc-bridge --config configs/bridge.yaml [--dataroot DIR] [--version "
         "v1.0-mini]\n"
         "                     [--scene NAME ...] [--rate R] [--lockstep] [--loop]\n"
         "                     [--summary-json OUT] [--domain-id N] [--fault-control FILE]\n"
         "                     [--start-on-signal]\n"
         "Replays a drive in the nuScenes v1.0 layout onto DDS: the camera rig (once, "
         "transient-local),\n"
         "each camera's images at their recorded times, ego state and tracks at 10 Hz and, with\n"
         "map_source: ground_truth, the ground-truth map at 10 Hz. See docs/bridge.md.\n"
         "  --config FILE        bridge configuration (required)\n"
         "  --dataroot DIR       dataroot holding v1.0-*/, samples/, sweeps/, maps/\n"
         "  --version V          table directory, e.g. v1.0-mini ('auto': the only v1.0-* one)\n"
         "  --scene NAME         replay only these scenes (repeatable; default all)\n"
         "  --rate R             1 real time, 2 twice as fast, 0 as fast as possible\n"
         "  --lockstep           publish the next 10 Hz cycle only when downstream answered the "
         "last\n"
         "  --loop               start again after the last scene (stamps keep increasing)\n"
         "  --summary-json OUT   write the final summary as JSON\n"
         "  --fault-control FILE play the faults this YAML file names while it says so\n"
         "                       (re-read when replaced; written by `mapunc soak`)\n"
         "  --start-on-signal    once subscribers have matched, replay only after SIGUSR1 (within\n"
         "                       wait_for_subscribers_s; sent by `mapunc run` when its recorder\n"
         "                       sees every bridge topic, so the recording misses no sample)\n" +
         std::string(dds::kDdsFlagsHelp);
}

}  // namespace mapunc::bridge
