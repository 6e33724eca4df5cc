#include "predictor_service/service_options.hpp"

#include "prediction/ego_agent.hpp"

namespace mapunc::predictor_service {

PredictorServiceConfig LoadPredictorServiceConfig(const std::string& path) {
  ConfigReader root = ConfigReader::FromFile(path);
  PredictorServiceConfig c;
  ConfigReader s = root.Child("service");
  const double ego_id = s.Double("ego_track_id", 0.0, 4294967295.0);
  if (ego_id != static_cast<double>(prediction::kEgoTrackId))
    throw s.Error("ego_track_id", "must be 4294967295 (0xFFFFFFFF), the id the contract reserves");
  c.engine = prediction::ParseEngineOptions(s);
  c.service.map_wait_ms = s.Double("map_wait_ms", 0.0, 1000.0);
  c.service.health_period_s = s.Double("health_period_s", 0.1, 60.0);
  c.predictor = prediction::ParsePredictorOptions(root.Child("predictor"));
  c.dds = dds::ParseDdsOptions(root.Child("dds"));
  c.dds.security_identity = "predictor";  // its grant in dds/security_grants.cpp
  root.Finish();
  return c;
}

}  // namespace mapunc::predictor_service
