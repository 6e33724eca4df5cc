// --duration as people write it, and clear refusals of anything else.
#include "run/soak_duration.hpp"

#include <gtest/gtest.h>

#include "common/args.hpp"

namespace mapunc::run {
namespace {

TEST(SoakDuration, SecondsMinutesAndHours) {
  EXPECT_DOUBLE_EQ(ParseDuration("3600s"), 3600.0);
  EXPECT_DOUBLE_EQ(ParseDuration("60m"), 3600.0);
  EXPECT_DOUBLE_EQ(ParseDuration("1h"), 3600.0);
  EXPECT_DOUBLE_EQ(ParseDuration("1.5h"), 5400.0);
  EXPECT_DOUBLE_EQ(ParseDuration("40"), 40.0);
  EXPECT_DOUBLE_EQ(ParseDuration(".5m"), 30.0);
}

TEST(SoakDuration, RefusesWhatIsNoDurationNamingTheText) {
  for (const char* bad :
       {"", "h", "10d", "1hh", "-5m", "0s", "abc", " 5s", "5 s", "inf", "1e400s"}) {
    try {
      ParseDuration(bad);
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const ArgError& e) {
      EXPECT_NE(std::string(e.what()).find(std::string("'") + bad + "'"), std::string::npos)
          << e.what();
    }
  }
}

}  // namespace
}  // namespace mapunc::run
