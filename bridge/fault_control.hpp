// Faults the bridge plays on request, for `mapunc soak`: cameras left out,
// corrupt JPEGs or tracks (common/bad_samples.hpp), every stamp shifted (a
// clock jump). They come from a small YAML file (`--fault-control FILE`) the
// soak rewrites (atomically, by rename) to turn a fault on and off while the
// replay goes on; the bridge re-reads it when it changes. A file is simpler
// than a control topic and keeps the fault machinery out of the contract.
#pragma once

#include <sys/types.h>

#include <cstdint>
#include <string>
#include <vector>

#include "common/config_reader.hpp"

namespace mapunc::bridge {

struct BridgeFaults {
  std::vector<std::string> drop_cameras;  // channels not published ("CAM_FRONT")
  std::string corrupt_images{};           // "none" or a BadImageCase name
  std::string corrupt_tracks{};           // "none" or a BadTracksCase name
  double stamp_offset_s{};                // added to every stamp sent
};

/// No fault at all.
BridgeFaults NoBridgeFaults();
/// Reads every key (drop_cameras, corrupt_images, corrupt_tracks,
/// stamp_offset_s); throws ConfigError naming file and key.
BridgeFaults ParseBridgeFaults(ConfigReader& root);
/// The YAML ParseBridgeFaults reads.
std::string FormatBridgeFaults(const BridgeFaults& f);
/// Writes `path` atomically (a temporary file renamed over it); false on failure.
bool WriteBridgeFaults(const std::string& path, const BridgeFaults& f);

/// The faults of the file as they are now. A missing file means none; a file
/// that does not parse is reported once and the previous faults stay.
class FaultControl {
 public:
  explicit FaultControl(std::string path);  // "" : never a fault
  /// Re-reads the file when it was replaced (checked at most every 20 ms).
  const BridgeFaults& Current();
  bool Dropped(int camera_index);  // by index into kCameraChannels

 private:
  std::string path_;
  BridgeFaults current_;
  int64_t next_check_ns_ = 0;
  ino_t inode_ = 0;
  int64_t mtime_ns_ = -1;
};

}  // namespace mapunc::bridge
