#include "prediction/stamp_guard.hpp"

#include <gtest/gtest.h>

namespace mapunc::prediction {
namespace {

constexpr int64_t kS = 1'000'000'000;
constexpr int64_t kT0 = 1'700'000'000 * kS;

StampGuard Guard() { return StampGuard({2 * kS, 5 * kS, 5}); }

TEST(StampGuard, InOrderStampsAreAcceptedAndRepeatsAndLateOnesDropped) {
  StampGuard g = Guard();
  EXPECT_EQ(g.Check(kT0), StampVerdict::kAccept);
  EXPECT_EQ(g.Check(kT0 + kS / 10), StampVerdict::kAccept);
  EXPECT_EQ(g.Check(kT0 + kS / 10), StampVerdict::kLate);  // a repeat
  EXPECT_EQ(g.Check(kT0), StampVerdict::kLate);            // 0.1 s back
  EXPECT_EQ(g.Check(kT0 + 2 * kS / 10), StampVerdict::kAccept);
}

TEST(StampGuard, AStreamStartingAgainFromAnEarlierTimeIsARestart) {
  StampGuard g = Guard();
  for (int k = 0; k < 450; ++k) ASSERT_EQ(g.Check(kT0 + k * kS / 10), StampVerdict::kAccept);
  EXPECT_EQ(g.Check(kT0), StampVerdict::kRestart);  // 45 s back: a replay looped
  EXPECT_EQ(g.Check(kT0 + kS / 10), StampVerdict::kAccept);
}

// Two messages an hour ahead, then the real stream again: a jump, then a
// return to the timeline before it (the caller restores what it had).
TEST(StampGuard, AGlitchAheadIsAJumpUndoneWhenTheStreamReturns) {
  StampGuard g = Guard();
  EXPECT_EQ(g.Check(kT0), StampVerdict::kAccept);
  EXPECT_EQ(g.Check(kT0 + 3600 * kS), StampVerdict::kJump);
  EXPECT_EQ(g.Check(kT0 + 3600 * kS + kS / 10), StampVerdict::kAccept);
  EXPECT_EQ(g.Check(kT0 + kS / 10), StampVerdict::kReturn);
  EXPECT_EQ(g.Check(kT0 + 2 * kS / 10), StampVerdict::kAccept);
}

// The next scene of a recorded drive, a day later: taken at once, and once
// it has held for `confirm` messages a step back is a restart, not a return.
TEST(StampGuard, ANewSceneAheadIsTakenAtOnceAndHolds) {
  StampGuard g = Guard();
  EXPECT_EQ(g.Check(kT0), StampVerdict::kAccept);
  const int64_t t1 = kT0 + 86400 * kS;
  EXPECT_EQ(g.Check(t1), StampVerdict::kJump);
  for (int k = 1; k <= 5; ++k) EXPECT_EQ(g.Check(t1 + k * kS / 10), StampVerdict::kAccept);
  EXPECT_EQ(g.Check(kT0 + kS / 10), StampVerdict::kRestart);
}

}  // namespace
}  // namespace mapunc::prediction
