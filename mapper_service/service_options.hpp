// Configuration of mapunc-mapper (configs/mapper.yaml): the `service:`
// section (rates, synchronisation), the `mapper:` section (the core's
// options) and the `dds:` section. Every key is required.
#pragma once

#include <string>

#include "dds/dds_options.hpp"
#include "mapping/mapper_options.hpp"

namespace mapunc::mapper_service {

struct ServiceOptions {
  double rate_hz{};         // at most this many maps per second (one per camera set)
  double max_skew_ms{};     // cameras of a set lie within this of its first camera
  double set_wait_ms{};     // wall time an incomplete set waits for its missing cameras
  double ego_max_age_ms{};  // ego state farther than this from the set: DEGRADED
  // Tracks (mapunc/tracks) farther than this from the set are not used for the
  // object mask (mapper.bev.object_mask); nearer ones are moved to the set's
  // stamp by their velocity.
  double tracks_max_age_ms{};
  double health_period_s{};
};

struct MapperServiceConfig {
  ServiceOptions service;
  mapping::MapperOptions mapper;
  dds::DdsOptions dds;
};

/// Reads and checks the whole file; throws ConfigError naming file and key.
MapperServiceConfig LoadMapperServiceConfig(const std::string& path);

}  // namespace mapunc::mapper_service
