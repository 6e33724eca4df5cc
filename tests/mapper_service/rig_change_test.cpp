#include "mapper_service/rig_change.hpp"

#include <gtest/gtest.h>

#include "common/nuscenes_rig.hpp"

namespace mapunc::mapper_service {
namespace {

std::vector<CameraCalibration> Halved() {
  std::vector<CameraCalibration> rig = NuScenesRig();
  for (auto& c : rig) c.fx /= 2, c.fy /= 2;
  return rig;
}

TEST(RigChange, FocalLengthsHalvedAreABadDisagreementNamingTheValues) {
  const std::string why = RigDisagreement(NuScenesRig(), Halved());
  EXPECT_NE(why.find("CAM_FRONT fx_px 1266"), std::string::npos) << why;
  EXPECT_NE(why.find("-> 633"), std::string::npos) << why;
}

TEST(RigChange, SmallChangesAndAddedCamerasAreNot) {
  std::vector<CameraCalibration> rig = NuScenesRig();
  for (auto& c : rig) c.fx *= 1.02, c.cx += 5, c.sensor_to_ego.translation.x() += 0.05;
  EXPECT_EQ(RigDisagreement(NuScenesRig(), rig), "");
  std::vector<CameraCalibration> more = NuScenesRig();
  more.push_back(more[0]);
  more.back().channel = "CAM_EXTRA";
  EXPECT_EQ(RigDisagreement(NuScenesRig(), more), "");
}

TEST(RigChange, MovedTurnedOrResizedCamerasAre) {
  std::vector<CameraCalibration> moved = NuScenesRig();
  moved[3].sensor_to_ego.translation.y() += 1.0;
  EXPECT_NE(RigDisagreement(NuScenesRig(), moved).find("CAM_BACK position"), std::string::npos);
  std::vector<CameraCalibration> turned = NuScenesRig();
  turned[1].sensor_to_ego.rotation =
      turned[1].sensor_to_ego.rotation * Eigen::Quaterniond(Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitY()));
  EXPECT_NE(RigDisagreement(NuScenesRig(), turned).find("orientation"), std::string::npos);
  std::vector<CameraCalibration> resized = NuScenesRig();
  resized[0].width = 800;
  EXPECT_NE(RigDisagreement(NuScenesRig(), resized).find("width_px"), std::string::npos);
}

TEST(RigGate, ABadRigIsRefusedUntilItComesThreeTimesInARow) {
  RigGate gate;
  const auto good = NuScenesRig();
  std::string why;
  EXPECT_EQ(gate.Judge({}, good, &why), RigGate::Verdict::kAdopt);  // the first rig
  EXPECT_EQ(gate.Judge(good, good, &why), RigGate::Verdict::kSame);
  EXPECT_EQ(gate.Judge(good, Halved(), &why), RigGate::Verdict::kRefuse);
  EXPECT_NE(why.find("kept the rig in use"), std::string::npos) << why;
  EXPECT_TRUE(gate.pending());
  // The good rig again: the bad one was a glitch, and its count starts over.
  EXPECT_EQ(gate.Judge(good, good, &why), RigGate::Verdict::kSame);
  EXPECT_FALSE(gate.pending());
  EXPECT_EQ(gate.Judge(good, Halved(), &why), RigGate::Verdict::kRefuse);
  EXPECT_EQ(gate.Judge(good, Halved(), &why), RigGate::Verdict::kRefuse);
  why.clear();
  EXPECT_EQ(gate.Judge(good, Halved(), &why), RigGate::Verdict::kAdopt);
  EXPECT_NE(why.find("fx_px"), std::string::npos) << "an adopted bad rig is still named";
  EXPECT_FALSE(gate.pending());
}

TEST(RigGate, ASmallRecalibrationIsAdoptedAtOnce) {
  RigGate gate;
  auto recal = NuScenesRig();
  recal[0].fx += 3.0;
  std::string why;
  EXPECT_EQ(gate.Judge(NuScenesRig(), recal, &why), RigGate::Verdict::kAdopt);
  EXPECT_EQ(why, "");
}

}  // namespace
}  // namespace mapunc::mapper_service
