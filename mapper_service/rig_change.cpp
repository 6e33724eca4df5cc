#include "mapper_service/rig_change.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace mapunc::mapper_service {
namespace {

constexpr double kMaxRelativeChange = 0.10;
constexpr double kMaxMoveM = 0.5;
constexpr double kMaxTurnRad = 10.0 * 3.14159265358979323846 / 180.0;

bool Off(double a, double b, double scale) {
  return std::abs(a - b) > kMaxRelativeChange * std::max(std::abs(scale), 1e-9);
}

std::string Describe(const std::string& camera, const char* what, double a, double b) {
  char buf[160];
  std::snprintf(buf, sizeof(buf), "camera rig changed badly: %s %s %.6g -> %.6g", camera.c_str(),
                what, a, b);
  return buf;
}

}  // namespace

std::string RigDisagreement(const std::vector<CameraCalibration>& current,
                            const std::vector<CameraCalibration>& next) {
  for (const auto& n : next) {
    const CameraCalibration* c = nullptr;
    for (const auto& x : current)
      if (x.channel == n.channel) c = &x;
    if (c == nullptr) continue;  // an added camera is not a disagreement
    if (c->width != n.width || c->height != n.height)
      return Describe(n.channel, "width_px", c->width, n.width) + " (height_px " +
             std::to_string(c->height) + " -> " + std::to_string(n.height) + ")";
    if (Off(c->fx, n.fx, c->fx)) return Describe(n.channel, "fx_px", c->fx, n.fx);
    if (Off(c->fy, n.fy, c->fy)) return Describe(n.channel, "fy_px", c->fy, n.fy);
    if (Off(c->cx, n.cx, c->width)) return Describe(n.channel, "cx_px", c->cx, n.cx);
    if (Off(c->cy, n.cy, c->height)) return Describe(n.channel, "cy_px", c->cy, n.cy);
    const double move = (c->sensor_to_ego.translation - n.sensor_to_ego.translation).norm();
    if (move > kMaxMoveM) return Describe(n.channel, "position (m moved)", 0.0, move);
    const double turn = c->sensor_to_ego.rotation.angularDistance(n.sensor_to_ego.rotation);
    if (turn > kMaxTurnRad)
      return Describe(n.channel, "orientation (deg turned)", 0.0, turn * 180.0 / 3.14159265358979);
  }
  return "";
}

RigGate::Verdict RigGate::Judge(const std::vector<CameraCalibration>& current,
                                const std::vector<CameraCalibration>& next, std::string* why) {
  if (SameRig(current, next)) {  // the rig in use again: whatever was pending was a glitch
    pending_.reset();
    pending_count_ = 0;
    pending_reason_.clear();
    return Verdict::kSame;
  }
  const std::string bad = current.empty() ? "" : RigDisagreement(current, next);
  if (bad.empty()) {
    pending_.reset();
    pending_count_ = 0;
    pending_reason_.clear();
    return Verdict::kAdopt;
  }
  if (pending_ && SameRig(*pending_, next)) {
    ++pending_count_;
  } else {
    pending_ = next;
    pending_count_ = 1;
  }
  if (pending_count_ >= kConfirmations) {
    pending_.reset();
    pending_count_ = 0;
    pending_reason_.clear();
    *why = bad;
    return Verdict::kAdopt;
  }
  pending_reason_ = bad + " (kept the rig in use; adopted if it comes " +
                    std::to_string(kConfirmations) + " times in a row)";
  *why = pending_reason_;
  return Verdict::kRefuse;
}

}  // namespace mapunc::mapper_service
