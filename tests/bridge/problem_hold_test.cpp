// The bridge's health after replay problems: DEGRADED at each new problem,
// OK again once the hold has passed without another.
#include "bridge/problem_hold.hpp"

#include <gtest/gtest.h>

namespace mapunc::bridge {
namespace {

constexpr int64_t kS = 1'000'000'000;

TEST(ProblemHold, DegradedAtANewProblemAndOkAgainAfterTheHold) {
  ProblemHold hold(5 * kS);
  EXPECT_FALSE(hold.Update(0, 1 * kS).has_value());  // no problem yet
  EXPECT_EQ(hold.Update(3, 2 * kS), true);
  EXPECT_TRUE(hold.degraded());
  EXPECT_FALSE(hold.Update(3, 6 * kS).has_value());  // 4 s later: still held
  EXPECT_EQ(hold.Update(4, 6 * kS), true);  // another one: its count, and the hold restarts
  EXPECT_FALSE(hold.Update(4, 10 * kS).has_value());
  EXPECT_EQ(hold.Update(4, 11 * kS), false);  // 5 s without a new one
  EXPECT_FALSE(hold.degraded());
  EXPECT_FALSE(hold.Update(4, 60 * kS).has_value());  // and stays OK
  EXPECT_EQ(hold.Update(5, 61 * kS), true);           // until the next
}

}  // namespace
}  // namespace mapunc::bridge
