#include "run/soak_stats.hpp"

#include <cmath>
#include <limits>

namespace mapunc::run {

uint32_t SeqTracker::Gap(const std::string& producer, uint32_t seq) {
  auto [it, fresh] = last_.emplace(producer, seq);
  if (fresh) return 0;
  const uint32_t last = it->second;
  it->second = seq;
  return seq > last + 1 ? seq - last - 1 : 0;
}

std::vector<Window> MinuteWindows(double duration_s) {
  std::vector<Window> w;
  for (double t = 0; t + 60.0 <= duration_s + 1e-9; t += 60.0) w.push_back({t, t + 60.0});
  if (w.empty() && duration_s > 0) w.push_back({0.0, duration_s});
  return w;
}

std::vector<Window> FaultWindows(const std::vector<FaultRecord>& faults, double duration_s) {
  std::vector<Window> w;
  for (const auto& f : faults)
    if (f.at_s) w.push_back({*f.at_s, (f.ends_s ? *f.ends_s : duration_s) + kRecoveryAllowanceS});
  return w;
}

bool InAny(const std::vector<Window>& windows, double t) {
  for (const auto& w : windows)
    if (w.Contains(t)) return true;
  return false;
}

double GrowthMbPerHour(const std::vector<ProcessSample>& samples, double skip_s) {
  // Per lifetime: its start, then the sums of the pooled (within-lifetime) fit.
  std::map<int, double> start;
  for (const auto& s : samples)
    if (!start.count(s.incarnation)) start[s.incarnation] = s.incarnation == 0 ? 0.0 : s.t_s;
  struct Sums {
    double n = 0, t = 0, y = 0;
  };
  std::map<int, Sums> mean;
  auto used = [&](const ProcessSample& s) { return s.t_s - start[s.incarnation] >= skip_s; };
  for (const auto& s : samples)
    if (used(s)) {
      Sums& m = mean[s.incarnation];
      m.n += 1, m.t += s.t_s, m.y += s.rss_mb;
    }
  double sxy = 0, sxx = 0, n = 0;
  for (const auto& s : samples)
    if (used(s)) {
      const Sums& m = mean[s.incarnation];
      const double dt = s.t_s - m.t / m.n, dy = s.rss_mb - m.y / m.n;
      sxy += dt * dy, sxx += dt * dt, n += 1;
    }
  if (n < 2 || sxx <= 0) return std::numeric_limits<double>::quiet_NaN();
  return sxy / sxx * 3600.0;
}

}  // namespace mapunc::run
