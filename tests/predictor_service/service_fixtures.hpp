// The predictor service's test inputs: the engine's synthetic road, tracks
// and ego (tests/prediction/engine_fixtures.hpp) and the shipped service
// configuration on a test's own DDS domain.
#pragma once

#include <string>

#include "predictor_service/service_options.hpp"
#include "tests/prediction/engine_fixtures.hpp"

namespace mapunc::predictor_service::testing {

using namespace prediction::testing;

inline PredictorServiceConfig Config(int domain) {
  PredictorServiceConfig c =
      LoadPredictorServiceConfig(std::string(MAPUNC_SOURCE_DIR) + "/configs/predictor.yaml");
  c.dds.domain_id = domain;
  c.dds.profiles_file = std::string(MAPUNC_SOURCE_DIR) + "/configs/dds/localhost.xml";
  return c;
}

}  // namespace mapunc::predictor_service::testing
