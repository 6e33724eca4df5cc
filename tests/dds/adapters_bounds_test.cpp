// The adapters' bounds (dds/adapters.hpp) are the IDL's: every bounded field
// of idl/*.idl is read from the IDL text and compared with the constant the
// adapters check against, so an IDL edit that forgets the adapters fails here.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <string>

#include "dds/adapters.hpp"

namespace mapunc::dds {
namespace {

// "Struct.field" -> bound, for every `sequence<T, N> field;` and `string<N> field;`
// (the bound of a sequence's element string is "Struct.field[]").
std::map<std::string, size_t> IdlBounds() {
  std::map<std::string, size_t> out;
  const std::regex struct_re(R"(^\s*struct\s+(\w+))");
  const std::regex seq_re(
      R"(sequence<\s*(string<\s*(\d+)\s*>|[\w:]+)\s*,\s*(\d+)\s*>\s+(\w+)\s*;)");
  const std::regex str_re(R"(^\s*string<\s*(\d+)\s*>\s+(\w+)\s*;)");
  for (const auto& f :
       std::filesystem::directory_iterator(std::string(MAPUNC_SOURCE_DIR) + "/idl")) {
    if (f.path().extension() != ".idl") continue;
    std::ifstream in(f.path());
    std::string line, current;
    while (std::getline(in, line)) {
      std::smatch m;
      if (std::regex_search(line, m, struct_re)) current = m[1];
      if (std::regex_search(line, m, seq_re)) {
        out[current + "." + m[4].str()] = std::stoul(m[3]);
        if (m[2].matched) out[current + "." + m[4].str() + "[]"] = std::stoul(m[2]);
      } else if (std::regex_search(line, m, str_re)) {
        out[current + "." + m[2].str()] = std::stoul(m[1]);
      }
    }
  }
  return out;
}

TEST(AdapterBounds, EveryBoundedIdlFieldHasTheAdaptersBound) {
  const std::map<std::string, size_t> expected = {
      {"CameraCalibration.camera_id", kMaxIdLength},
      {"CameraRig.cameras", kMaxCameras},
      {"CameraImage.camera_id", kMaxIdLength},
      {"CameraImage.encoding", kMaxEncodingLength},
      {"CameraImage.data", kMaxImageBytes},
      {"MessageHeader.frame_id", kMaxIdLength},
      {"MessageHeader.producer", kMaxIdLength},
      {"MessageHeader.input_stamps_ns", kMaxInputStamps},
      {"InputRate.topic", kMaxHealthTopicLength},
      {"InputRate.rejected_by_reason", kMaxRejectionReasons},
      {"RejectionCount.reason", kMaxIdLength},
      {"ServiceHealth.service", kMaxIdLength},
      {"ServiceHealth.inputs", kMaxHealthInputs},
      {"ServiceHealth.last_error", kMaxLastErrorLength},
      {"MapElement.class_probabilities", kMaxMapClasses},
      {"MapElement.vertices", kMaxElementVertices},
      {"ProbVectorMap.class_names", kMaxMapClasses},
      {"ProbVectorMap.class_names[]", kMaxIdLength},
      {"ProbVectorMap.elements", kMaxMapElements},
      {"TrajectoryMode.points", kMaxTrajectoryPoints},
      {"AgentPrediction.modes", kMaxModes},
      {"PredictedTrajectories.agents", kMaxAgents},
      {"TrackedObjects.objects", kMaxObjects},
  };
  const std::map<std::string, size_t> idl = IdlBounds();
  // Both directions: a new bounded field needs its adapter bound listed here.
  for (const auto& [field, bound] : idl) {
    auto it = expected.find(field);
    ASSERT_NE(it, expected.end()) << field << " (bound " << bound
                                  << ") has no adapter bound in this test";
    EXPECT_EQ(it->second, bound) << field;
  }
  for (const auto& [field, bound] : expected)
    EXPECT_TRUE(idl.count(field)) << field << " is not a bounded field of idl/*.idl";
}

}  // namespace
}  // namespace mapunc::dds
