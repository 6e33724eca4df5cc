#include "bridge/start_signal.hpp"

#include <gtest/gtest.h>

#include <csignal>

namespace mapunc::bridge {
namespace {

// The handler turns SIGUSR1 from "terminate" into "go"; until it arrives the
// wait reports that it did not come.
TEST(StartSignal, WaitsForSigusr1AndReportsWhetherItCame) {
  InstallStartSignalHandler();
  EXPECT_FALSE(StartSignalled());
  EXPECT_FALSE(WaitForStartSignal(0.05));
  ASSERT_EQ(std::raise(SIGUSR1), 0);  // without the handler this would end the test binary
  EXPECT_TRUE(StartSignalled());
  EXPECT_TRUE(WaitForStartSignal(0.0));
}

}  // namespace
}  // namespace mapunc::bridge
