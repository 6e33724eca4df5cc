// Fault plans: the shipped default has every kind once and fits a 5-minute
// and an hour-long soak; each kind takes exactly its keys (a wrong key or
// value names the file and the key path); the times scale to --duration and
// a plan that cannot fit is refused naming the fault. The schedule turns a
// plan into begin/end actions in time order.
#include "run/soak_plan.hpp"

#include <gtest/gtest.h>

#include <set>

#include "run/soak_schedule.hpp"

namespace mapunc::run {
namespace {

const std::string kDefaultPlan = std::string(MAPUNC_SOURCE_DIR) + "/configs/soak_faults.yaml";

FaultPlan Parse(const std::string& yaml) {
  ConfigReader r = ConfigReader::FromString(yaml, "plan.yaml");
  return ParseFaultPlan(r);
}

// The message of the ConfigError `yaml` raises ("" when it parses).
std::string ErrorOf(const std::string& yaml) {
  try {
    Parse(yaml);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(SoakPlan, TheDefaultPlanHasEveryKindOnceAndFitsFiveMinutesAndAnHour) {
  const FaultPlan p = LoadFaultPlan(kDefaultPlan);
  std::multiset<std::string> kinds;
  for (const auto& f : p.faults) kinds.insert(FaultKindName(f.kind));
  for (const auto& k : FaultKindNames()) EXPECT_EQ(kinds.count(k), 1u) << k;
  EXPECT_EQ(kinds.size(), FaultKindNames().size());
  EXPECT_NO_THROW(ScaleFaultPlan(p, 300));
  const FaultPlan hour = ScaleFaultPlan(p, 3600);
  EXPECT_DOUBLE_EQ(hour.faults[0].at_s, p.faults[0].at_s * 12);
  EXPECT_DOUBLE_EQ(hour.faults[0].length_s, p.faults[0].length_s);  // lengths are kept
}

TEST(SoakPlan, EachKindReadsItsOwnKeys) {
  const FaultPlan p = Parse(
      "span_s: 100\nfaults:\n"
      "  - {kind: clock_jump, at_s: 60, duration_s: 4, jump_s: -30}\n"
      "  - {kind: kill, target: predictor, at_s: 10, restart_after_s: 1.5}\n"
      "  - {kind: corrupt, at_s: 40, duration_s: 3, images: none, tracks: huge_position}\n"
      "  - {kind: restart_bridge, at_s: 30}\n"
      "  - {kind: drop_camera, target: CAM_BACK, at_s: 50, duration_s: 2}\n"
      "  - {kind: stop, target: mapper, at_s: 20, duration_s: 2}\n");
  ASSERT_EQ(p.faults.size(), 6u);
  EXPECT_EQ(p.faults[0].kind, FaultKind::kKill);  // in time order
  EXPECT_EQ(p.faults[0].target, "predictor");
  EXPECT_DOUBLE_EQ(p.faults[0].ends_s(), 11.5);
  EXPECT_EQ(p.faults[1].kind, FaultKind::kStop);
  EXPECT_EQ(p.faults[2].kind, FaultKind::kRestartBridge);
  EXPECT_DOUBLE_EQ(p.faults[2].length_s, 0.0);
  EXPECT_EQ(p.faults[3].target, "tracks");
  EXPECT_EQ(p.faults[3].tracks_case, "huge_position");
  EXPECT_EQ(p.faults[4].target, "CAM_BACK");
  EXPECT_DOUBLE_EQ(p.faults[5].jump_s, -30.0);
}

TEST(SoakPlan, ABadKeyOrValueNamesTheFileAndTheKey) {
  const std::string head = "span_s: 100\nfaults:\n";
  struct Case {
    std::string yaml, expected;
  } cases[] = {
      {head + "  - {kind: kill, target: mapper, at_s: 10, duration_s: 2}\n",
       "plan.yaml: faults[0].restart_after_s: missing required key"},
      {head + "  - {kind: kill, target: mapper, at_s: 10, restart_after_s: 2, duration_s: 2}\n",
       "plan.yaml: faults[0].duration_s: unknown key"},
      {head + "  - {kind: explode, at_s: 10}\n",
       "plan.yaml: faults[0].kind: 'explode' is not one of"},
      {head + "  - {kind: stop, target: recorder, at_s: 10, duration_s: 2}\n",
       "plan.yaml: faults[0].target: 'recorder'"},
      {head + "  - {kind: drop_camera, target: CAM_TOP, at_s: 10, duration_s: 2}\n",
       "plan.yaml: faults[0].target: 'CAM_TOP'"},
      {head + "  - {kind: stop, target: mapper, at_s: -1, duration_s: 2}\n",
       "plan.yaml: faults[0].at_s: -1 is out of range"},
      {head + "  - {kind: restart_bridge, at_s: 5}\n  - {kind: corrupt, at_s: 10, duration_s: 2, "
              "images: none, tracks: none}\n",
       "plan.yaml: faults[1].images: images and tracks are both none"},
      {head + "  - {kind: corrupt, at_s: 10, duration_s: 2, images: fuzzy, tracks: none}\n",
       "plan.yaml: faults[0].images: 'fuzzy' is not one of"},
      {head + "  - {kind: clock_jump, at_s: 10, duration_s: 2, jump_s: 0}\n",
       "plan.yaml: faults[0].jump_s: 0 is no jump"},
      {"span_s: 100\nfaults: {kind: kill}\n", "plan.yaml: faults: must be a list"},
      {"faults: []\n", "plan.yaml: span_s: missing required key"},
      {"span_s: 100\nfaults: []\nfault: []\n", "plan.yaml: fault: unknown key"},
  };
  for (const auto& c : cases) {
    const std::string e = ErrorOf(c.yaml);
    EXPECT_NE(e.find(c.expected), std::string::npos) << "got: " << e << "\nfor:\n" << c.yaml;
  }
}

TEST(SoakPlan, TimesScaleToTheDurationAndAPlanThatCannotFitIsRefused) {
  const FaultPlan p = Parse(
      "span_s: 100\nfaults:\n"
      "  - {kind: stop, target: mapper, at_s: 20, duration_s: 10}\n"
      "  - {kind: drop_camera, target: CAM_FRONT, at_s: 60, duration_s: 10}\n");
  const FaultPlan twice = ScaleFaultPlan(p, 200);
  EXPECT_DOUBLE_EQ(twice.faults[0].at_s, 40.0);
  EXPECT_DOUBLE_EQ(twice.faults[1].at_s, 120.0);
  EXPECT_DOUBLE_EQ(twice.faults[1].length_s, 10.0);
  // In 50 s: 10..20 s and 30..40 s, 5 s or more of settling after each. In
  // 30 s: 6..16 s and 18..28 s, only 2 s before the second.
  EXPECT_NO_THROW(ScaleFaultPlan(p, 50));
  try {
    ScaleFaultPlan(p, 30);
    FAIL() << "a plan that cannot fit was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("faults[0] (stop"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("plan.yaml"), std::string::npos) << e.what();
  }
}

TEST(SoakSchedule, EveryFaultBeginsAndEndsInTimeOrderWithWhatTheBridgePlays) {
  const FaultPlan p = Parse(
      "span_s: 100\nfaults:\n"
      "  - {kind: kill, target: mapper, at_s: 10, restart_after_s: 2}\n"
      "  - {kind: restart_bridge, at_s: 20}\n"
      "  - {kind: stop, target: predictor, at_s: 30, duration_s: 3}\n"
      "  - {kind: corrupt, at_s: 40, duration_s: 5, images: truncated, tracks: nan_position}\n"
      "  - {kind: clock_jump, at_s: 50, duration_s: 5, jump_s: 3600}\n"
      "  - {kind: drop_camera, target: CAM_BACK, at_s: 60, duration_s: 5}\n");
  const std::vector<SoakAction> a = ScheduleOf(p);
  ASSERT_EQ(a.size(), 12u);
  for (size_t i = 1; i < a.size(); ++i) EXPECT_LE(a[i - 1].t_s, a[i].t_s);
  for (size_t i = 0; i < a.size(); i += 2) {
    EXPECT_EQ(a[i].fault, a[i + 1].fault);
    EXPECT_TRUE(a[i].begins && !a[i].ends);
    EXPECT_TRUE(a[i + 1].ends && !a[i + 1].begins);
  }
  EXPECT_EQ(a[0].type, SoakAction::kKill);
  EXPECT_EQ(a[0].service, "mapper");
  EXPECT_EQ(a[1].type, SoakAction::kStart);
  EXPECT_DOUBLE_EQ(a[1].t_s, 12.0);
  EXPECT_EQ(a[2].type, SoakAction::kKill);  // restart_bridge: killed and started at once
  EXPECT_EQ(a[3].type, SoakAction::kStart);
  EXPECT_EQ(a[3].service, "bridge");
  EXPECT_DOUBLE_EQ(a[3].t_s, 20.0);
  EXPECT_EQ(a[4].type, SoakAction::kStop);
  EXPECT_EQ(a[5].type, SoakAction::kContinue);
  EXPECT_EQ(a[6].faults.corrupt_images, "truncated");
  EXPECT_EQ(a[6].faults.corrupt_tracks, "nan_position");
  EXPECT_EQ(a[7].faults.corrupt_images, "none");  // the end: the bridge plays nothing
  EXPECT_DOUBLE_EQ(a[8].faults.stamp_offset_s, 3600.0);
  EXPECT_DOUBLE_EQ(a[9].faults.stamp_offset_s, 0.0);
  EXPECT_EQ(a[10].faults.drop_cameras, std::vector<std::string>{"CAM_BACK"});
  EXPECT_TRUE(a[11].faults.drop_cameras.empty());
}

}  // namespace
}  // namespace mapunc::run
