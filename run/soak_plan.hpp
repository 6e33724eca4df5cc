// A soak's fault plan (YAML, docs/robustness.md "Soak"): which faults, on
// what, when and for how long. Read strictly with the project's config reader
// (every key of a fault's kind required, no other); the times are written for
// a soak of `span_s` and scaled to the soak's --duration.
#pragma once

#include <string>
#include <vector>

#include "common/config_reader.hpp"

namespace mapunc::run {

enum class FaultKind { kKill, kStop, kRestartBridge, kDropCamera, kCorrupt, kClockJump };
/// "kill", "stop", "restart_bridge", "drop_camera", "corrupt", "clock_jump".
const std::vector<std::string>& FaultKindNames();
const std::string& FaultKindName(FaultKind k);

struct PlannedFault {
  FaultKind kind{};
  /// kill, stop: the service; drop_camera: the channel; corrupt: "images",
  /// "tracks" or "images,tracks"; restart_bridge, clock_jump: "bridge".
  std::string target{};
  double at_s{};
  /// kill: restart_after_s; stop, drop_camera, corrupt, clock_jump:
  /// duration_s; restart_bridge: 0 (restarted at once).
  double length_s{};
  std::string images_case{}, tracks_case{};  // corrupt: a bad case or "none"
  double jump_s{};                           // clock_jump: added to every stamp
  double ends_s() const { return at_s + length_s; }
};

struct FaultPlan {
  std::string origin;                // the file, for messages
  double span_s{};                   // the soak length the times are written for
  std::vector<PlannedFault> faults;  // by at_s
};

/// Throws ConfigError naming the file and the key ("faults[2].duration_s").
FaultPlan ParseFaultPlan(ConfigReader& root);
FaultPlan LoadFaultPlan(const std::string& path);

/// Time a fault needs after its end before the next one (or the soak's end):
/// its recovery is measured there.
constexpr double kFaultSettleS = 5.0;

/// The plan with its start times scaled by duration_s / span_s (lengths kept).
/// Throws std::runtime_error naming the fault that would overlap the next or
/// not end kFaultSettleS before the end.
FaultPlan ScaleFaultPlan(const FaultPlan& plan, double duration_s);

}  // namespace mapunc::run
