// Replay progress: a one-line bar redrawn in place on a terminal (scene, sim
// time, percent, achieved rate), plain log lines at an interval otherwise.
#pragma once

#include <cstdint>
#include <string>

#include "bridge/bridge_options.hpp"

namespace mapunc::bridge {

struct ProgressState {
  std::string scene;
  int scene_index = 0;  // 0-based
  int scene_count = 0;
  double scene_time_s = 0.0;  // recorded time since the scene start
  double scene_duration_s = 0.0;
  double overall_fraction = 0.0;  // of all scenes of this pass
  double achieved_rate = 0.0;     // recorded s per wall s so far
};

class Progress {
 public:
  Progress(ProgressMode mode, double log_interval_s);
  /// Cheap to call often: draws at most 10 times a second (bar) or every
  /// interval (log); `force` draws now (a scene's last state).
  void Update(const ProgressState& s, bool force = false);
  /// Ends the bar line.
  void Finish();
  bool uses_bar() const { return bar_; }
  static std::string FormatBar(const ProgressState& s, int width);

 private:
  bool bar_ = false;
  bool enabled_ = true;
  double interval_s_;
  int64_t last_draw_ns_ = 0;
  bool drawn_ = false;
};

}  // namespace mapunc::bridge
