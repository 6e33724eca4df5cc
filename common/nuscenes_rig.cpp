#include "common/nuscenes_rig.hpp"

namespace mapunc {

std::vector<CameraCalibration> NuScenesRig() {
  struct Row {
    double t[3];
    double q[4];  // w, x, y, z
    double f, cx, cy;
  };
  static const Row kRows[kNumCameras] = {
      {{1.7008, 0.0159, 1.5110},
       {0.499802, -0.503032, 0.499780, -0.497371},
       1266.417,
       816.267,
       491.507},
      {{1.5508, -0.4934, 1.4957},
       {0.206035, -0.202694, 0.682451, -0.671361},
       1260.847,
       807.968,
       495.334},
      {{1.5239, 0.4946, 1.5093},
       {0.675727, -0.673627, 0.212140, -0.211228},
       1272.598,
       826.615,
       479.752},
      {{0.0283, 0.0035, 1.5791},
       {0.503787, -0.497402, -0.494185, 0.504550},
       809.221,
       829.220,
       481.778},
      {{1.0357, 0.4848, 1.5910},
       {0.692419, -0.703162, -0.116483, 0.112033},
       1256.741,
       792.113,
       492.776},
      {{1.0149, -0.4806, 1.5624},
       {0.122810, -0.132401, -0.700431, 0.690496},
       1259.514,
       807.253,
       501.196},
  };
  std::vector<CameraCalibration> rig;
  for (int i = 0; i < kNumCameras; ++i) {
    const Row& r = kRows[i];
    CameraCalibration c;
    c.channel = kCameraChannels[i];
    c.width = 1600;
    c.height = 900;
    c.fx = c.fy = r.f;
    c.cx = r.cx;
    c.cy = r.cy;
    c.sensor_to_ego.translation = Eigen::Vector3d(r.t[0], r.t[1], r.t[2]);
    c.sensor_to_ego.rotation = Eigen::Quaterniond(r.q[0], r.q[1], r.q[2], r.q[3]).normalized();
    rig.push_back(c);
  }
  return rig;
}

}  // namespace mapunc
