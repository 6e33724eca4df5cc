// Configuration of mapunc-predictor (configs/predictor.yaml): the `service:`
// section, the `predictor:` section (the core's options) and the `dds:`
// section. Every key is required; unknown keys stop the service.
#pragma once

#include <cstdint>
#include <string>

#include "dds/dds_options.hpp"
#include "prediction/predictor_options.hpp"

namespace mapunc::predictor_service {

struct ServiceOptions {
  double rate_hz = 10.0;                // nominal; one output per tracks message
  double max_tracks_age_s = 0.5;        // (informative) tracks are predicted at their own stamp
  double map_wait_ms = 200.0;           // a tracks message waits this long for a newer map
  uint32_t ego_track_id = 0xFFFFFFFFu;  // reserved id of the ego's own prediction
  bool predict_ego = true;
  double health_period_s = 1.0;
};

struct PredictorServiceConfig {
  ServiceOptions service;
  prediction::PredictorOptions predictor;
  dds::DdsOptions dds;
};

/// Reads and checks the whole file; throws ConfigError naming file and key.
PredictorServiceConfig LoadPredictorServiceConfig(const std::string& path);

}  // namespace mapunc::predictor_service
