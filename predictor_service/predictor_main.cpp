// mapunc-predictor: map + tracks + ego state in, multimodal trajectories out.
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "common/args.hpp"
#include "common/sd_notify.hpp"
#include "dds/dds_options.hpp"
#include "dds/shutdown.hpp"
#include "predictor_service/predictor_node.hpp"
#include "predictor_service/service_options.hpp"

int main(int argc, char** argv) {
  try {
    std::vector<std::string> flags = {"config"};
    flags.insert(flags.end(), mapunc::dds::kDdsValueFlags.begin(),
                 mapunc::dds::kDdsValueFlags.end());
    mapunc::Args args(argc, argv, flags, {});
    if (args.Help()) {
      std::printf(
          "usage: mapunc-predictor --config configs/predictor.yaml [--domain-id N]\n"
          "       [--dds-profiles FILE] [--dds-participant-profile NAME]\n"
          "Subscribes to mapunc/map, mapunc/tracks and mapunc/ego_state; publishes\n"
          "mapunc/predictions (6 modes x 3 s for every tracked agent and the ego, track id\n"
          "4294967295) once per tracks message, and health on mapunc/health "
          "(docs/predictor.md).\n");
      return 0;
    }
    auto config = mapunc::predictor_service::LoadPredictorServiceConfig(args.Required("config"));
    mapunc::dds::ApplyDdsArgs(config.dds, args);
    mapunc::dds::InstallShutdownHandlers();
    mapunc::predictor_service::PredictorNode node(config);
    mapunc::sd::NotifyReady();  // DDS entities exist (systemd Type=notify)
    node.Run();
    mapunc::sd::NotifyStopping();
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mapunc-predictor: %s\n", e.what());
    return 1;
  }
}
