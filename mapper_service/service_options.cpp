#include "mapper_service/service_options.hpp"

namespace mapunc::mapper_service {

MapperServiceConfig LoadMapperServiceConfig(const std::string& path) {
  ConfigReader root = ConfigReader::FromFile(path);
  MapperServiceConfig c;
  ConfigReader s = root.Child("service");
  c.service.rate_hz = s.Double("rate_hz", 0.1, 100.0);
  c.service.max_skew_ms = s.Double("max_skew_ms", 0.0, 1000.0);
  c.service.set_wait_ms = s.Double("set_wait_ms", 1.0, 10000.0);
  c.service.ego_max_age_ms = s.Double("ego_max_age_ms", 1.0, 10000.0);
  c.service.tracks_max_age_ms = s.Double("tracks_max_age_ms", 1.0, 10000.0);
  c.service.health_period_s = s.Double("health_period_s", 0.1, 60.0);
  c.mapper = mapping::ParseMapperOptions(root.Child("mapper"));
  c.dds = dds::ParseDdsOptions(root.Child("dds"));
  c.dds.security_identity = "mapper";  // its grant in dds/security_grants.cpp
  root.Finish();
  return c;
}

}  // namespace mapunc::mapper_service
