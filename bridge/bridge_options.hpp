// Options of mapunc-bridge, from configs/bridge.yaml (every key required, see
// common/config_reader.hpp) and then the command line, which wins:
//   --dataroot DIR --version V --scene NAME (repeatable) --rate R --lockstep
//   --loop --summary-json OUT --domain-id N --fault-control FILE --start-on-signal
#pragma once

#include <string>
#include <vector>

#include "common/args.hpp"
#include "common/config_reader.hpp"
#include "dds/dds_options.hpp"
#include "drive/ground_truth_map.hpp"
#include "drive/track_resampler.hpp"

namespace mapunc::bridge {

enum class ImageEncoding { kJpeg, kBgr8 };  // jpeg: the recorded file bytes; bgr8: decoded
enum class MapSource { kNone, kGroundTruth };
enum class ProgressMode { kAuto, kBar, kLog, kOff };  // auto: bar on a terminal, else log lines

struct LockstepOptions {
  bool enabled{};
  std::string topic{};  // or "mapunc/map": the answer a cycle waits for
  double timeout_s{};   // then the cycle counts as timed out and replay goes on
};

struct BridgeOptions {
  std::string dataroot;
  std::string version;              // "auto": the only v1.0-* directory under dataroot
  std::vector<std::string> scenes;  // empty: all scenes, in table order
  double rate{};                    // 1 real time, 2 twice as fast, 0 as fast as possible
  bool loop{};
  LockstepOptions lockstep;
  ImageEncoding encoding{};
  MapSource map_source{};
  drive::GtOptions ground_truth;
  drive::ResampleOptions resample;  // tick rate and interpolation of ego state / tracks
  ProgressMode progress{};
  double log_interval_s{};
  double wait_for_subscribers_s{};  // wait up to this long for a matched image reader
  double health_period_s{};
  double rig_period_s{};      // the camera rig again this often (replay time); 0: on change only
  std::string summary_json;   // "" : none
  std::string fault_control;  // --fault-control FILE (mapunc soak); "" : none
  bool start_on_signal{};     // --start-on-signal: replay only after SIGUSR1 (mapunc run)
  dds::DdsOptions dds;
};

/// Reads the `bridge:` and `dds:` sections; throws ConfigError with file and key path.
BridgeOptions ParseBridgeOptions(ConfigReader& root);
/// Value and boolean flags of the bridge (for Args).
const std::vector<std::string>& BridgeValueFlags();
const std::vector<std::string>& BridgeBoolFlags();
/// Applies the command-line flags over the configuration; throws ArgError on bad values.
void ApplyBridgeArgs(BridgeOptions& options, const Args& args);
/// Resolves version "auto" against the dataroot; throws std::runtime_error when ambiguous.
std::string ResolveVersion(const std::string& dataroot, const std::string& version);
/// The --help text.
std::string BridgeUsage();

}  // namespace mapunc::bridge
