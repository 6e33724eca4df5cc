#include "bridge/start_signal.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <csignal>
#include <thread>

namespace mapunc::bridge {
namespace {

// The handler turns SIGUSR1 from "terminate" into "go": until it arrives the
// wait says it did not come; arriving during a wait, it ends it at once. (The
// flag is the process's: one test, in order.)
TEST(StartSignal, WaitsForSigusr1AndReportsWhetherItCame) {
  InstallStartSignalHandler();
  EXPECT_FALSE(StartSignalled());
  EXPECT_FALSE(WaitForStartSignal(0.05));
  const auto t0 = std::chrono::steady_clock::now();
  std::thread sender([] {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    std::raise(SIGUSR1);  // without the handler this would end the test binary
  });
  EXPECT_TRUE(WaitForStartSignal(30.0));
  sender.join();
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(20))
      << "the wait ran to its end instead of ending at the signal";
  EXPECT_TRUE(StartSignalled());
  EXPECT_TRUE(WaitForStartSignal(0.0));
}

}  // namespace
}  // namespace mapunc::bridge
