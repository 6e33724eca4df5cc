// The shipped configuration, for tests that mean "the mapper / predictor we
// ship": the option structs carry no values of their own, configs/*.yaml is
// their one source.
#pragma once

#include <string>

#include "common/config_reader.hpp"
#include "mapping/mapper_options.hpp"
#include "prediction/prediction_engine.hpp"
#include "prediction/predictor_options.hpp"

namespace mapunc::testing {

inline std::string ShippedConfigPath(const std::string& name) {
  return std::string(MAPUNC_SOURCE_DIR) + "/configs/" + name;
}

/// The `mapper:` section of configs/mapper.yaml.
inline mapping::MapperOptions ShippedMapperOptions() {
  ConfigReader root = ConfigReader::FromFile(ShippedConfigPath("mapper.yaml"));
  ConfigReader m = root.Child("mapper");
  mapping::MapperOptions o = mapping::ParseMapperOptions(m);
  m.Finish();
  return o;
}

/// The `predictor:` section of configs/predictor.yaml.
inline prediction::PredictorOptions ShippedPredictorOptions() {
  ConfigReader root = ConfigReader::FromFile(ShippedConfigPath("predictor.yaml"));
  ConfigReader p = root.Child("predictor");
  prediction::PredictorOptions o = prediction::ParsePredictorOptions(p);
  p.Finish();
  return o;
}

/// What the service's engine reads of configs/predictor.yaml's `service:` section.
inline prediction::EngineOptions ShippedEngineOptions() {
  ConfigReader root = ConfigReader::FromFile(ShippedConfigPath("predictor.yaml"));
  ConfigReader service = root.Child("service");
  return prediction::ParseEngineOptions(service);
}

}  // namespace mapunc::testing
