#include "common/args.hpp"

#include <gtest/gtest.h>

#include <vector>

#include "common/log.hpp"

namespace mapunc {
namespace {

Args Parse(std::vector<std::string> words, const std::vector<std::string>& value_flags = {},
           const std::vector<std::string>& bool_flags = {}) {
  static std::vector<std::string> storage;
  storage = std::move(words);
  std::vector<char*> argv;
  for (auto& w : storage) argv.push_back(w.data());
  return Args(static_cast<int>(argv.size()), argv.data(), value_flags, bool_flags);
}

TEST(Args, ValuesBooleansAndPositionals) {
  const Args a =
      Parse({"mapunc-x", "--rate", "2.5", "--loop", "--out=dir", "pos"}, {"rate", "out"}, {"loop"});
  EXPECT_DOUBLE_EQ(a.Double("rate", 0.0), 2.5);
  EXPECT_TRUE(a.Has("loop"));
  EXPECT_EQ(a.Get("out"), "dir");
  EXPECT_EQ(a.Positional(), std::vector<std::string>{"pos"});
  EXPECT_THROW(Parse({"x", "--nope"}), ArgError);
  EXPECT_THROW(Parse({"x", "--rate"}, {"rate"}), ArgError);
}

TEST(Args, VersionAlonePrintsTheProgramsVersionAndExits) {
  EXPECT_EXIT(Parse({"/usr/bin/mapunc-mapper", "--version"}), ::testing::ExitedWithCode(0), "");
  // A program whose --version takes a drive's table version: with a value it is that value.
  const Args a = Parse({"mapunc-bridge", "--version", "v1.0-mini"}, {"version"});
  EXPECT_EQ(a.Get("version"), "v1.0-mini");
  EXPECT_EXIT(Parse({"mapunc-bridge", "--version"}, {"version"}), ::testing::ExitedWithCode(0), "");
}

TEST(Args, LogLevelIsTakenByEveryProgramAndCheckedForItsValue) {
  Parse({"x", "--log-level", "error"});
  EXPECT_EQ(CurrentLogLevel(), LogLevel::kError);
  Parse({"x", "--log-level=debug"});
  EXPECT_EQ(CurrentLogLevel(), LogLevel::kDebug);
  SetLogLevel(LogLevel::kInfo);
  try {
    Parse({"x", "--log-level", "loud"});
    FAIL() << "no error for --log-level loud";
  } catch (const ArgError& e) {
    EXPECT_NE(std::string(e.what()).find("debug info warn error"), std::string::npos) << e.what();
  }
  EXPECT_THROW(Parse({"x", "--log-level"}), ArgError);
}

TEST(RunOrReportFailure, ReturnsTheBodysStatusOrReportsWhatItThrew) {
  EXPECT_EQ(RunOrReportFailure("mapunc-x", [] { return 3; }), 3);
  EXPECT_EQ(RunOrReportFailure("mapunc-x", []() -> int { throw ArgError("--n must be > 0"); }), 2);
  EXPECT_EQ(RunOrReportFailure("mapunc-x", []() -> int { throw std::runtime_error("no file"); }),
            1);
}

TEST(ReportFailure, UsageErrorsExitTwoOtherErrorsOne) {
  EXPECT_EQ(ReportFailure("mapunc-x", ArgError("--rate must be >= 0")), 2);
  EXPECT_EQ(ReportFailure("mapunc-x", std::runtime_error("cannot open 'a.db3'")), 1);
}

}  // namespace
}  // namespace mapunc
