// The change the ablation reports: (with - without) / without, in percent,
// and no number where one of the two is missing.
#include "run/ablation_scoring.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace mapunc::run {
namespace {

using nlohmann::json;

TEST(AblationScoring, ChangeIsWithMinusWithoutOverWithoutInPercent) {
  EXPECT_DOUBLE_EQ(ChangePercent({{"minADE", 0.9}}, {{"minADE", 1.2}}, "minADE"), -25.0);
  EXPECT_DOUBLE_EQ(ChangePercent({{"MR", 0.06}}, {{"MR", 0.05}}, "MR"), 20.0);
}

TEST(AblationScoring, ChangeIsNotANumberWhenARowOrFigureIsMissingOrWithoutIsZero) {
  EXPECT_TRUE(std::isnan(ChangePercent(json(), {{"MR", 0.05}}, "MR")));
  EXPECT_TRUE(std::isnan(ChangePercent({{"MR", 0.05}}, {{"minADE", 1.0}}, "MR")));
  EXPECT_TRUE(std::isnan(ChangePercent({{"MR", "x"}}, {{"MR", 0.05}}, "MR")));
  EXPECT_TRUE(std::isnan(ChangePercent({{"MR", 0.05}}, {{"MR", 0.0}}, "MR")));
}

}  // namespace
}  // namespace mapunc::run
