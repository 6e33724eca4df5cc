// Every command of the `mapunc` tool registers itself from the mapunc_tools
// library: one dropped by the linker (a static archive keeps no object that
// nothing refers to) would be missing from `mapunc --help` and from here.
#include "tools/command_registry.hpp"

#include <gtest/gtest.h>

namespace mapunc::tools {
namespace {

TEST(CommandRegistry, HoldsEveryCommandOfTheToolWithASummary) {
  for (const char* name : {"synth", "run", "record", "map", "eval", "experiment", "viz", "topic"}) {
    ASSERT_EQ(Commands().count(name), 1u) << name;
    EXPECT_FALSE(Commands().at(name).summary.empty()) << name;
    EXPECT_TRUE(static_cast<bool>(Commands().at(name).run)) << name;
  }
}

}  // namespace
}  // namespace mapunc::tools
