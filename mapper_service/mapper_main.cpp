// mapunc-mapper: camera images + rig + ego state in, probabilistic vector map out.
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "common/args.hpp"
#include "common/sd_notify.hpp"
#include "dds/dds_options.hpp"
#include "dds/shutdown.hpp"
#include "mapper_service/mapper_node.hpp"
#include "mapper_service/service_options.hpp"

int main(int argc, char** argv) {
  try {
    std::vector<std::string> flags = {"config"};
    flags.insert(flags.end(), mapunc::dds::kDdsValueFlags.begin(),
                 mapunc::dds::kDdsValueFlags.end());
    mapunc::Args args(argc, argv, flags, {});
    if (args.Help()) {
      std::printf(
          "usage: mapunc-mapper --config configs/mapper.yaml [--domain-id N]\n"
          "       [--dds-profiles FILE] [--dds-participant-profile NAME]\n"
          "Subscribes to the six camera images, the camera rig and the ego state, publishes\n"
          "mapunc/map at the configured rate and health on mapunc/health (docs/mapper.md).\n");
      return 0;
    }
    auto config = mapunc::mapper_service::LoadMapperServiceConfig(args.Required("config"));
    mapunc::dds::ApplyDdsArgs(config.dds, args);
    mapunc::dds::InstallShutdownHandlers();
    mapunc::mapper_service::MapperNode node(config);
    mapunc::sd::NotifyReady();  // DDS entities exist (systemd Type=notify)
    node.Run();
    mapunc::sd::NotifyStopping();
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mapunc-mapper: %s\n", e.what());
    return 1;
  }
}
