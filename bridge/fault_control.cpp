#include "bridge/fault_control.hpp"

#include <sys/stat.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <sstream>

#include "common/bad_samples.hpp"
#include "common/camera_model.hpp"
#include "common/log.hpp"
#include "common/time.hpp"

namespace mapunc::bridge {
namespace {

std::vector<std::string> WithNone(const std::vector<std::string>& names) {
  std::vector<std::string> v = {"none"};
  v.insert(v.end(), names.begin(), names.end());
  return v;
}

bool IsCameraChannel(const std::string& c) {
  return std::find(std::begin(kCameraChannels), std::end(kCameraChannels), c) !=
         std::end(kCameraChannels);
}

}  // namespace

BridgeFaults NoBridgeFaults() {
  BridgeFaults f;
  f.corrupt_images = "none";
  f.corrupt_tracks = "none";
  f.stamp_offset_s = 0.0;
  return f;
}

BridgeFaults ParseBridgeFaults(ConfigReader& root) {
  BridgeFaults f;
  f.drop_cameras = root.StringList("drop_cameras");
  for (const auto& c : f.drop_cameras)
    if (!IsCameraChannel(c))
      throw root.Error("drop_cameras", "'" + c + "' is not a camera channel");
  f.corrupt_images = root.Enum("corrupt_images", WithNone(BadImageCaseNames()));
  f.corrupt_tracks = root.Enum("corrupt_tracks", WithNone(BadTracksCaseNames()));
  f.stamp_offset_s = root.Double("stamp_offset_s", -1e7, 1e7);
  root.Finish();
  return f;
}

std::string FormatBridgeFaults(const BridgeFaults& f) {
  std::ostringstream os;
  os.precision(17);
  os << "# faults mapunc-bridge plays now (written by mapunc soak)\ndrop_cameras: [";
  for (size_t i = 0; i < f.drop_cameras.size(); ++i) os << (i ? ", " : "") << f.drop_cameras[i];
  os << "]\ncorrupt_images: " << f.corrupt_images << "\ncorrupt_tracks: " << f.corrupt_tracks
     << "\nstamp_offset_s: " << f.stamp_offset_s << "\n";
  return os.str();
}

bool WriteBridgeFaults(const std::string& path, const BridgeFaults& f) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp);
    out << FormatBridgeFaults(f);
    if (!out.good()) return false;
  }
  return std::rename(tmp.c_str(), path.c_str()) == 0;
}

FaultControl::FaultControl(std::string path) : path_(std::move(path)), current_(NoBridgeFaults()) {}

const BridgeFaults& FaultControl::Current() {
  if (path_.empty()) return current_;
  const int64_t now = MonoNowNs();
  if (now < next_check_ns_) return current_;
  next_check_ns_ = now + 20'000'000;
  struct stat st {};
  if (::stat(path_.c_str(), &st) != 0) {
    current_ = NoBridgeFaults();
    inode_ = 0, mtime_ns_ = -1;
    return current_;
  }
  const int64_t mtime = st.st_mtim.tv_sec * 1'000'000'000LL + st.st_mtim.tv_nsec;
  if (st.st_ino == inode_ && mtime == mtime_ns_) return current_;
  inode_ = st.st_ino, mtime_ns_ = mtime;
  try {
    ConfigReader r = ConfigReader::FromFile(path_);
    current_ = ParseBridgeFaults(r);
    LOG_INFO("bridge", "fault control "
                           << path_ << " now: corrupt images " << current_.corrupt_images
                           << ", tracks " << current_.corrupt_tracks << ", stamps +"
                           << current_.stamp_offset_s << " s, " << current_.drop_cameras.size()
                           << " camera(s) dropped");
  } catch (const ConfigError& e) {
    LOG_WARN("bridge", "fault control ignored: " << e.what());
  }
  return current_;
}

bool FaultControl::Dropped(int camera_index) {
  const auto& d = Current().drop_cameras;
  return camera_index >= 0 && camera_index < kNumCameras &&
         std::find(d.begin(), d.end(), kCameraChannels[camera_index]) != d.end();
}

}  // namespace mapunc::bridge
