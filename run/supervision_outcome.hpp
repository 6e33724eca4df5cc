// What the live part of a run leaves behind for the summary: how each service
// process ended, what the camera monitor saw, what was dropped on the way.
// Plain data (no DDS), so the summary is built and tested without processes.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "run/child_process.hpp"

namespace mapunc::run {

/// One camera image as the run's monitor received it: publish time per image
/// stamp (for the end-to-end latency) and its arrival (for the rates). Images
/// are not stored.
struct CameraArrival {
  int channel = 0;                                       // index into kCameraChannels
  int64_t stamp_ns = 0, publish_ns = 0, receive_ns = 0;  // receive_ns: wall clock
  uint32_t seq = 0;
  std::string producer;
};

/// How one service process ended.
struct ProcessReport {
  std::string name;  // "bridge", "mapper", "predictor"
  ExitStatus status;
  bool killed = false;         // SIGKILL was needed after the stop timeout
  bool stopped_by_us = false;  // still running when the run stopped it
  /// A service asked to stop should exit 0; the bridge ends on its own with 0.
  bool Clean() const { return !killed && status.Success(); }
};

struct SupervisionOutcome {
  bool interrupted = false;  // Ctrl-C / SIGTERM reached the run
  bool failed = false;       // a service did not come up or ended during the run
  std::string failure;       // why (when failed)
  double wall_s = 0;         // from the first service started to the last one stopped
  std::vector<ProcessReport> processes;
  std::vector<CameraArrival> cameras;
  /// Per topic: samples the run's readers lost (queue full, write failures,
  /// lost as reported by DDS).
  std::map<std::string, uint64_t> dropped;
};

}  // namespace mapunc::run
