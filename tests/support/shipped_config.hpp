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

/// `parse` applied to the `section:` mapping of configs/<file>, every key read.
template <typename Parse>
auto ParseShippedSection(const std::string& file, const std::string& section, Parse parse) {
  ConfigReader root = ConfigReader::FromFile(ShippedConfigPath(file));
  ConfigReader child = root.Child(section);
  auto options = parse(child);
  child.Finish();
  return options;
}

/// The `mapper:` section of configs/mapper.yaml.
inline mapping::MapperOptions ShippedMapperOptions() {
  return ParseShippedSection("mapper.yaml", "mapper", mapping::ParseMapperOptions);
}

/// The `predictor:` section of configs/predictor.yaml.
inline prediction::PredictorOptions ShippedPredictorOptions() {
  return ParseShippedSection("predictor.yaml", "predictor", prediction::ParsePredictorOptions);
}

/// What the service's engine reads of configs/predictor.yaml's `service:` section.
inline prediction::EngineOptions ShippedEngineOptions() {
  ConfigReader root = ConfigReader::FromFile(ShippedConfigPath("predictor.yaml"));
  ConfigReader service = root.Child("service");
  return prediction::ParseEngineOptions(service);
}

}  // namespace mapunc::testing
