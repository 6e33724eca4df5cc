// The pipeline secured end to end on this host: mapunc-bridge -> mapunc-mapper
// -> mapunc-predictor as processes with `--security DIR` (identities from
// `mapunc security init`) on configs/dds/localhost-secure.xml, and
// `mapunc record` as the observer. Every topic flows and nothing is lost;
// the same run unsecured prints the figures to compare (docs/deploy.md).
#include <gtest/gtest.h>

#include <cstdlib>

#include "tests/deploy/pipeline_fixture.hpp"

namespace mapunc::deploy {
namespace {

using namespace testing;

TEST(SecurePipeline, EveryTopicFlowsSecuredAndNothingIsLost) {
  GeneratedDrive d("secure_pipeline");
  ASSERT_TRUE(d.ok) << Slurp(d.root + "/synth.log");
  const std::string sec = d.root + "/security";
  ASSERT_EQ(std::system((kBin + "/mapunc security init --out " + sec + " > " + d.root +
                         "/security.log 2>&1")
                            .c_str()),
            0)
      << Slurp(d.root + "/security.log");
  PipelineSetup s;
  s.dir = d.root + "/secured";
  s.drive = d.drive;
  s.domain = 66;
  s.security_dir = sec;
  s.bridge_profiles = s.consumer_profiles = kSource + "/configs/dds/localhost-secure.xml";
  const PipelineResult r = RunPipeline(s);
  PrintFigures("secured (configs/dds/localhost-secure.xml, domain 66)", r);
  ExpectEverythingDelivered(r);
}

TEST(SecurePipeline, TheSameRunUnsecuredForComparison) {
  GeneratedDrive d("secure_pipeline");
  ASSERT_TRUE(d.ok) << Slurp(d.root + "/synth.log");
  PipelineSetup s;
  s.dir = d.root + "/plain";
  s.drive = d.drive;
  s.domain = 67;
  s.bridge_profiles = s.consumer_profiles = kSource + "/configs/dds/localhost.xml";
  const PipelineResult r = RunPipeline(s);
  PrintFigures("plain (configs/dds/localhost.xml, domain 67)", r);
  ExpectEverythingDelivered(r);
}

}  // namespace
}  // namespace mapunc::deploy
