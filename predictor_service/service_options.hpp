// Configuration of mapunc-predictor (configs/predictor.yaml): the `service:`
// section, the `predictor:` section (the core's options) and the `dds:`
// section. Every key is required; unknown keys stop the service. The structs
// carry no shipped values: the YAML is their only source.
#pragma once

#include <string>

#include "dds/dds_options.hpp"
#include "prediction/prediction_engine.hpp"
#include "prediction/predictor_options.hpp"

namespace mapunc::predictor_service {

struct ServiceOptions {
  double map_wait_ms{};  // a tracks message waits this long for a newer map
  double health_period_s{};
};

struct PredictorServiceConfig {
  ServiceOptions service;
  prediction::EngineOptions engine;  // service.predict_ego
  prediction::PredictorOptions predictor;
  dds::DdsOptions dds;
};

/// Reads and checks the whole file; throws ConfigError naming file and key.
PredictorServiceConfig LoadPredictorServiceConfig(const std::string& path);

}  // namespace mapunc::predictor_service
