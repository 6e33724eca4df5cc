#include "synth/camera_rig.hpp"

namespace mapunc::synth {

int64_t CameraExposureOffsetUs(int camera_index) {
  // FRONT, FRONT_RIGHT, FRONT_LEFT, BACK, BACK_LEFT, BACK_RIGHT, fired as a
  // clockwise sweep starting at the front: front-left last.
  static const int64_t kOffsets[6] = {2500, 10800, 44200, 27500, 35800, 19200};
  return kOffsets[camera_index];
}

}  // namespace mapunc::synth
