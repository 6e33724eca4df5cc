// mapunc-mapper: camera images + rig + ego state in, probabilistic vector map out.
#include "dds/service_main.hpp"
#include "mapper_service/mapper_node.hpp"
#include "mapper_service/service_options.hpp"

namespace {
constexpr const char* kUsage =
    "usage: mapunc-mapper --config configs/mapper.yaml [--domain-id N]\n"
    "       [--dds-profiles FILE] [--dds-participant-profile NAME] [--security DIR]\n"
    "Subscribes to the six camera images, the camera rig and the ego state; maps each\n"
    "camera set as soon as it is complete (at most service.rate_hz sets per second) and\n"
    "publishes mapunc/map, and health on mapunc/health (docs/mapper.md).\n";
}  // namespace

int main(int argc, char** argv) {
  using namespace mapunc::mapper_service;
  return mapunc::dds::RunService<MapperNode>(argc, argv, "mapunc-mapper", kUsage,
                                             LoadMapperServiceConfig);
}
