#include "prediction/motion_state.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

namespace mapunc::prediction {
namespace {
double SpeedAlong(const HistoryStep& h) {
  return std::max(0.0, h.vx * std::cos(h.yaw) + h.vy * std::sin(h.yaw));
}

// The rate of change of the yaw rate over the last k steps: the heading (unwrapped,
// relative to now) fitted by least squares with a parabola in time.
double YawAcceleration(const std::vector<HistoryStep>& history, int k, double dt) {
  const int n = static_cast<int>(history.size());
  Eigen::Matrix3d normal = Eigen::Matrix3d::Zero();
  Eigen::Vector3d rhs = Eigen::Vector3d::Zero();
  double heading = 0.0;
  for (int j = 0; j <= k; ++j) {
    if (j > 0) heading += WrapAngle(history[n - 1 - j].yaw - history[n - j].yaw);
    const double t = -j * dt;
    const Eigen::Vector3d row(1.0, t, 0.5 * t * t);
    normal += row * row.transpose();
    rhs += row * heading;
  }
  return normal.ldlt().solve(rhs)(2);
}
}  // namespace

MotionState EstimateMotion(const AgentTrack& track, const PredictorOptions& o) {
  MotionState m;
  if (track.history.empty()) return m;
  const HistoryStep& cur = track.history.back();
  m.pose = {cur.x, cur.y, WrapAngle(cur.yaw)};
  const int n = static_cast<int>(track.history.size());
  const double dt = o.step_s;
  m.speed_mps = SpeedAlong(cur);
  if (m.speed_mps == 0.0 && std::hypot(cur.vx, cur.vy) == 0.0 && n >= 2) {
    // No velocity in the track: difference the last two positions.
    const HistoryStep& prev = track.history[n - 2];
    const double dx = cur.x - prev.x, dy = cur.y - prev.y;
    m.speed_mps = std::max(0.0, (dx * std::cos(cur.yaw) + dy * std::sin(cur.yaw)) / dt);
  }
  const bool pedestrian = track.cls == AgentClass::kPedestrian;
  const double vmax = pedestrian ? o.pedestrian_max_speed_mps * 2.0 : o.max_speed_mps * 1.5;
  m.speed_mps = std::min(m.speed_mps, vmax);
  const int k = std::min(10, n - 1);  // look back up to 1 s
  if (k >= 3) {
    const HistoryStep& old = track.history[n - 1 - k];
    if (m.speed_mps > 1.0) {
      // The mean over the window lags a yaw rate that is changing (a curve being entered
      // or left): carried forward by its trend (yaw_trend_s, fitted on real tracks).
      const double mean_rate = WrapAngle(cur.yaw - old.yaw) / (k * dt);
      const double trend = o.yaw_trend_s > 0.0 ? YawAcceleration(track.history, k, dt) : 0.0;
      m.yaw_rate_rps = std::clamp(mean_rate + o.yaw_trend_s * trend, -0.8, 0.8);
    }
    m.accel_mps2 = std::clamp((m.speed_mps - std::min(SpeedAlong(old), vmax)) / (k * dt),
                              -o.max_decel_mps2, o.max_accel_mps2);
  }
  // Recent poses for the lane match, newest first.
  const int back = std::max(1, static_cast<int>(std::lround(o.lane_match_history_s / dt)));
  for (int j : {0, back / 2, back}) {
    if (j > n - 1 || (m.num_recent > 0 && j == 0)) break;
    const HistoryStep& h = track.history[n - 1 - j];
    m.recent[m.num_recent++] = {h.x, h.y, WrapAngle(h.yaw)};
  }
  if (n >= 2) {
    const HistoryStep& first = track.history.front();
    m.history_speed_mps = std::hypot(cur.x - first.x, cur.y - first.y) / ((n - 1) * dt);
  }
  return m;
}

}  // namespace mapunc::prediction
