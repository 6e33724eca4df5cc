#include "bridge/progress.hpp"

#include <unistd.h>

#include <algorithm>
#include <cstdio>

#include "common/log.hpp"
#include "common/time.hpp"

namespace mapunc::bridge {

Progress::Progress(ProgressMode mode, double log_interval_s) : interval_s_(log_interval_s) {
  enabled_ = mode != ProgressMode::kOff;
  bar_ = mode == ProgressMode::kBar || (mode == ProgressMode::kAuto && ::isatty(STDERR_FILENO));
}

std::string Progress::FormatBar(const ProgressState& s, int width) {
  const double f = std::clamp(s.overall_fraction, 0.0, 1.0);
  const int filled = static_cast<int>(f * width + 0.5);
  std::string bar(static_cast<size_t>(filled), '#');
  bar.append(static_cast<size_t>(width - filled), '.');
  char buf[256];
  std::snprintf(buf, sizeof(buf), "%s [%d/%d] %6.1f/%.1f s [%s] %5.1f%%  x%.2f", s.scene.c_str(),
                s.scene_index + 1, s.scene_count, s.scene_time_s, s.scene_duration_s, bar.c_str(),
                100.0 * f, s.achieved_rate);
  return buf;
}

void Progress::Update(const ProgressState& s, bool force) {
  if (!enabled_) return;
  const int64_t now = MonoNowNs();
  const double since = 1e-9 * static_cast<double>(now - last_draw_ns_);
  if (bar_) {
    if (drawn_ && since < 0.1 && !force) return;
    std::fprintf(stderr, "\r%s\033[K", FormatBar(s, 30).c_str());
    std::fflush(stderr);
  } else {
    if (drawn_ && since < interval_s_ && !force) return;
    char buf[256];
    std::snprintf(buf, sizeof(buf), "%s (%d/%d): %.1f/%.1f s, %.1f%% done, x%.2f real time",
                  s.scene.c_str(), s.scene_index + 1, s.scene_count, s.scene_time_s,
                  s.scene_duration_s, 100.0 * s.overall_fraction, s.achieved_rate);
    LOG_INFO("bridge", buf);
  }
  drawn_ = true;
  last_draw_ns_ = now;
}

void Progress::Finish() {
  if (enabled_ && bar_ && drawn_) std::fprintf(stderr, "\n");
  drawn_ = false;
}

}  // namespace mapunc::bridge
