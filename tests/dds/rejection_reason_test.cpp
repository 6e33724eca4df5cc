#include "dds/rejection_reason.hpp"

#include <gtest/gtest.h>

#include "dds/adapters.hpp"
#include "dds/bad_samples.hpp"

namespace mapunc::dds {
namespace {

// Each adapter-level bad case, made from a valid sample and converted back,
// fails with a reason text that maps to the key the case promises.
TEST(RejectionReason, EveryAdapterCaseMapsToItsKey) {
  const std::vector<CameraCalibration> rig_core = [] {
    std::vector<CameraCalibration> r(2);
    for (int i = 0; i < 2; ++i) {
      r[i].channel = i ? "CAM_BACK" : "CAM_FRONT";
      r[i].width = 1600, r[i].height = 900, r[i].fx = r[i].fy = 1266, r[i].cx = 800, r[i].cy = 450;
    }
    return r;
  }();
  int checked = 0;
  for (const BadCase& c : AllBadCases()) {
    std::string error;
    const std::string name = c.name;
    if (c.target == BadTarget::kCameraRig && name != "halved") {
      msg::CameraRig m;
      ASSERT_TRUE(ToMsg(rig_core, 1000, &m).ok());
      Spoil(c, 1000, &m);
      std::vector<CameraCalibration> out;
      error = FromMsg(m, &out).error();
    } else if (c.target == BadTarget::kEgoState && name.rfind("stamp_", 0) != 0) {
      EgoState e;
      e.stamp_ns = 1000;
      msg::EgoState m;
      ASSERT_TRUE(ToMsg(e, &m).ok());
      Spoil(c, 1000, &m);
      EgoState out;
      error = FromMsg(m, &out).error();
    } else if (c.target == BadTarget::kTrackedObjects &&
               (name.rfind("stamp_", 0) != 0 || name == "stamp_future" || name == "stamp_past")) {
      TrackedObjects t;
      t.stamp_ns = 1000;
      t.agents.resize(1);
      t.agents[0].length_m = 4, t.agents[0].existence_prob = 0.9;
      msg::TrackedObjects m;
      ASSERT_TRUE(ToMsg(t, &m).ok());
      Spoil(c, 1000, &m);
      TrackedObjects out;
      error = FromMsg(m, &out).error();
    } else {
      continue;
    }
    EXPECT_FALSE(error.empty()) << c << " passed the adapters";
    EXPECT_EQ(RejectionReason(error), c.reason) << c << ": " << error;
    ++checked;
  }
  EXPECT_GT(checked, 20);
}

TEST(RejectionReason, ServiceTextsMapToTheirKeys) {
  EXPECT_EQ(RejectionReason("tracks stamp not after the last one (late or repeated)"),
            "stamp_order");
  EXPECT_EQ(RejectionReason("JPEG header says 30000x30000, the camera rig says 1600x900"),
            "jpeg_size");
  EXPECT_EQ(RejectionReason("CAM_FRONT: corrupt JPEG data (libjpeg: Corrupt JPEG data: bad "
                            "Huffman code)"),
            "corrupt_jpeg");
  EXPECT_EQ(RejectionReason("not a JPEG (no start-of-image marker, 20 bytes)"), "not_jpeg");
  EXPECT_EQ(RejectionReason("camera rig changed badly: CAM_FRONT fx_px 1266 -> 633"),
            "rig_changed");
  EXPECT_EQ(RejectionReason("something nobody foresaw"), "other");
}

}  // namespace
}  // namespace mapunc::dds
