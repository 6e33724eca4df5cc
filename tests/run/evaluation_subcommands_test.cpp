// A scoring step that fails says why in the summary, in the step's own words (its log's
// last "error:" line), and where its log is when it said nothing.
#include "run/evaluation_subcommands.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <string>

namespace mapunc::run {
namespace {

std::string Log(const std::string& name) {
  return ::testing::TempDir() + "/" + name + "_" + std::to_string(::getpid()) + ".log";
}

RunOptions Shell() {
  RunOptions o;
  o.self = "/bin/sh";  // stands in for `mapunc`: the subcommand's words are a script
  return o;
}

TEST(BackgroundSubcommand, AFailureCarriesTheLastErrorLineOfItsLog) {
  BackgroundSubcommand step(Shell(), "eval map",
                            {"-c",
                             "echo 'mapunc eval: error: first'; echo progress; "
                             "echo 'mapunc eval: error: no map expansion for location "
                             "boston-seaport: nothing to score' >&2; exit 1"},
                            Log("step_error"));
  EXPECT_FALSE(step.Finish());
  EXPECT_EQ(step.failure(), "no map expansion for location boston-seaport: nothing to score");
}

TEST(BackgroundSubcommand, AFailureWithoutAnErrorLineNamesTheLog) {
  const std::string log = Log("step_silent");
  BackgroundSubcommand step(Shell(), "eval prediction", {"-c", "echo working; exit 2"}, log);
  EXPECT_FALSE(step.Finish());
  EXPECT_EQ(step.failure(), "`mapunc eval prediction` failed; see " + log);
}

TEST(BackgroundSubcommand, ASuccessHasNoFailure) {
  BackgroundSubcommand step(Shell(), "eval map", {"-c", "echo 'error: only a word'; exit 0"},
                            Log("step_ok"));
  EXPECT_TRUE(step.Finish());
  EXPECT_EQ(step.failure(), "");
}

}  // namespace
}  // namespace mapunc::run
