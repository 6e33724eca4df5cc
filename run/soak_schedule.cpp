#include "run/soak_schedule.hpp"

#include <algorithm>

namespace mapunc::run {

bridge::BridgeFaults BridgeFaultsOf(const PlannedFault& f) {
  bridge::BridgeFaults b = bridge::NoBridgeFaults();
  if (f.kind == FaultKind::kDropCamera) b.drop_cameras = {f.target};
  if (f.kind == FaultKind::kCorrupt)
    b.corrupt_images = f.images_case, b.corrupt_tracks = f.tracks_case;
  if (f.kind == FaultKind::kClockJump) b.stamp_offset_s = f.jump_s;
  return b;
}

std::vector<SoakAction> ScheduleOf(const FaultPlan& plan) {
  std::vector<SoakAction> out;
  for (size_t i = 0; i < plan.faults.size(); ++i) {
    const PlannedFault& f = plan.faults[i];
    const int n = static_cast<int>(i);
    auto add = [&](SoakAction::Type type, double t, bool begins, bool ends,
                   const bridge::BridgeFaults& faults = bridge::NoBridgeFaults()) {
      out.push_back({type, t, n, f.target, faults, begins, ends});
    };
    switch (f.kind) {
      case FaultKind::kKill:
      case FaultKind::kRestartBridge:  // restart_bridge: length 0, started again at once
        add(SoakAction::kKill, f.at_s, true, false);
        add(SoakAction::kStart, f.ends_s(), false, true);
        break;
      case FaultKind::kStop:
        add(SoakAction::kStop, f.at_s, true, false);
        add(SoakAction::kContinue, f.ends_s(), false, true);
        break;
      case FaultKind::kDropCamera:
      case FaultKind::kCorrupt:
      case FaultKind::kClockJump:
        add(SoakAction::kBridgeFaults, f.at_s, true, false, BridgeFaultsOf(f));
        add(SoakAction::kBridgeFaults, f.ends_s(), false, true);
        break;
    }
  }
  std::stable_sort(out.begin(), out.end(),
                   [](const SoakAction& a, const SoakAction& b) { return a.t_s < b.t_s; });
  return out;
}

}  // namespace mapunc::run
