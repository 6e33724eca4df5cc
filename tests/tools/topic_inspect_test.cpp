#include "tools/topic_inspect.hpp"

#include <gtest/gtest.h>

namespace mapunc::tools {
namespace {

const char* const kDoc = R"(header:
  stamp_ns: 42
  frame_id: ego
elements:
  - score: 0.5
    vertices: [{x_m: 1, y_m: 2}]
  - score: 0.25
)";

TEST(NormalizeTopic, AcceptsTheLeadingSlashRos2Writes) {
  EXPECT_EQ(NormalizeTopic("/mapunc/map"), "mapunc/map");
  EXPECT_EQ(NormalizeTopic("mapunc/map"), "mapunc/map");
}

TEST(SelectYamlField, FollowsKeysAndListIndices) {
  EXPECT_EQ(SelectYamlField(kDoc, "header.stamp_ns"), "42\n");
  EXPECT_EQ(SelectYamlField(kDoc, "elements.1.score"), "0.25\n");
  EXPECT_EQ(SelectYamlField(kDoc, "elements.0.vertices.0.y_m"), "2\n");
}

TEST(SelectYamlField, NamesWhatIsMissingAndWhatIsThere) {
  try {
    SelectYamlField(kDoc, "header.stamp");
    FAIL() << "no error for a missing field";
  } catch (const ArgError& e) {
    EXPECT_EQ(std::string(e.what()),
              "--field header.stamp: 'header' has no field 'stamp' (fields: stamp_ns, frame_id)");
  }
  try {
    SelectYamlField(kDoc, "elements.5");
    FAIL() << "no error for an index past the end";
  } catch (const ArgError& e) {
    EXPECT_NE(std::string(e.what()).find("(0..1)"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace mapunc::tools
