// mapunc-mapper: camera images + rig + ego state in, probabilistic vector map out.
#include <cstdio>
#include <exception>

#include "common/args.hpp"
#include "dds/dds_options.hpp"
#include "dds/shutdown.hpp"
#include "mapper_service/mapper_node.hpp"
#include "mapper_service/service_options.hpp"

int main(int argc, char** argv) {
  try {
    mapunc::Args args(argc, argv, {"config", "domain-id"}, {});
    if (args.Help()) {
      std::printf(
          "usage: mapunc-mapper --config configs/mapper.yaml [--domain-id N]\n"
          "Subscribes to the six camera images, the camera rig and the ego state, publishes\n"
          "mapunc/map at the configured rate and health on mapunc/health (docs/mapper.md).\n");
      return 0;
    }
    auto config = mapunc::mapper_service::LoadMapperServiceConfig(args.Required("config"));
    mapunc::dds::ApplyDomainOverride(config.dds, args.Int("domain-id", -1));
    mapunc::dds::InstallShutdownHandlers();
    mapunc::mapper_service::MapperNode node(config);
    node.Run();
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mapunc-mapper: %s\n", e.what());
    return 1;
  }
}
