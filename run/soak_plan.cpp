#include "run/soak_plan.hpp"

#include <algorithm>
#include <iterator>
#include <stdexcept>

#include "common/bad_samples.hpp"
#include "common/camera_model.hpp"
#include "run/format_double.hpp"

namespace mapunc::run {
namespace {

constexpr double kMaxSeconds = 1e7;

std::vector<std::string> WithNone(const std::vector<std::string>& names) {
  std::vector<std::string> v = {"none"};
  v.insert(v.end(), names.begin(), names.end());
  return v;
}

PlannedFault ParseFault(ConfigReader& f) {
  PlannedFault p;
  const std::string kind = f.Enum("kind", FaultKindNames());
  p.kind = static_cast<FaultKind>(
      std::find(FaultKindNames().begin(), FaultKindNames().end(), kind) - FaultKindNames().begin());
  p.at_s = f.Double("at_s", 0.0, kMaxSeconds);
  switch (p.kind) {
    case FaultKind::kKill:
      p.target = f.Enum("target", {"mapper", "predictor", "bridge"});
      p.length_s = f.Double("restart_after_s", 0.0, 3600.0);
      break;
    case FaultKind::kStop:
      p.target = f.Enum("target", {"mapper", "predictor", "bridge"});
      p.length_s = f.Double("duration_s", 0.1, 3600.0);
      break;
    case FaultKind::kRestartBridge:
      p.target = "bridge";
      break;
    case FaultKind::kDropCamera:
      p.target = f.Enum("target", std::vector<std::string>(std::begin(kCameraChannels),
                                                           std::end(kCameraChannels)));
      p.length_s = f.Double("duration_s", 0.1, 3600.0);
      break;
    case FaultKind::kCorrupt:
      p.length_s = f.Double("duration_s", 0.1, 3600.0);
      p.images_case = f.Enum("images", WithNone(BadImageCaseNames()));
      p.tracks_case = f.Enum("tracks", WithNone(BadTracksCaseNames()));
      if (p.images_case == "none" && p.tracks_case == "none")
        throw f.Error("images", "images and tracks are both none: nothing to corrupt");
      p.target = p.images_case == "none"   ? "tracks"
                 : p.tracks_case == "none" ? "images"
                                           : "images,tracks";
      break;
    case FaultKind::kClockJump:
      p.target = "bridge";
      p.length_s = f.Double("duration_s", 0.1, 3600.0);
      p.jump_s = f.Double("jump_s", -1e6, 1e6);
      if (p.jump_s == 0.0) throw f.Error("jump_s", "0 is no jump");
      break;
  }
  return p;
}

}  // namespace

const std::vector<std::string>& FaultKindNames() {
  static const std::vector<std::string> n = {"kill",        "stop",    "restart_bridge",
                                             "drop_camera", "corrupt", "clock_jump"};
  return n;
}

const std::string& FaultKindName(FaultKind k) { return FaultKindNames()[static_cast<size_t>(k)]; }

FaultPlan ParseFaultPlan(ConfigReader& root) {
  FaultPlan plan;
  plan.origin = root.origin();
  plan.span_s = root.Double("span_s", 1.0, kMaxSeconds);
  for (ConfigReader& f : root.ChildList("faults")) plan.faults.push_back(ParseFault(f));
  root.Finish();
  std::stable_sort(plan.faults.begin(), plan.faults.end(),
                   [](const PlannedFault& a, const PlannedFault& b) { return a.at_s < b.at_s; });
  return plan;
}

FaultPlan LoadFaultPlan(const std::string& path) {
  ConfigReader r = ConfigReader::FromFile(path);
  return ParseFaultPlan(r);
}

FaultPlan ScaleFaultPlan(const FaultPlan& plan, double duration_s) {
  FaultPlan out = plan;
  const double factor = duration_s / plan.span_s;
  for (auto& f : out.faults) f.at_s *= factor;
  for (size_t i = 0; i < out.faults.size(); ++i) {
    const PlannedFault& f = out.faults[i];
    const double limit = i + 1 < out.faults.size() ? out.faults[i + 1].at_s : duration_s;
    if (f.ends_s() + kFaultSettleS > limit)
      throw std::runtime_error(
          plan.origin + ": the plan does not fit in " + FormatDouble("%g", duration_s) +
          " s: faults[" + std::to_string(i) + "] (" + FaultKindName(f.kind) + ", at " +
          FormatDouble("%.1f", f.at_s) + " s after scaling) ends at " +
          FormatDouble("%.1f", f.ends_s()) + " s, less than " + FormatDouble("%g", kFaultSettleS) +
          " s before " + (i + 1 < out.faults.size() ? "the next fault" : "the end"));
  }
  return out;
}

}  // namespace mapunc::run
