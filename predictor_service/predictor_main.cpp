// mapunc-predictor: map + tracks + ego state in, multimodal trajectories out.
#include "dds/service_main.hpp"
#include "predictor_service/predictor_node.hpp"
#include "predictor_service/service_options.hpp"

namespace {
constexpr const char* kUsage =
    "usage: mapunc-predictor --config configs/predictor.yaml [--domain-id N]\n"
    "       [--dds-profiles FILE] [--dds-participant-profile NAME] [--security DIR]\n"
    "Subscribes to mapunc/map, mapunc/tracks and mapunc/ego_state; publishes\n"
    "mapunc/predictions (6 modes x 3 s for every tracked agent and the ego, track id\n"
    "4294967295) once per tracks message, as soon as the next map arrives (at most\n"
    "service.map_wait_ms later), and health on mapunc/health (docs/predictor.md).\n";
}  // namespace

int main(int argc, char** argv) {
  using namespace mapunc::predictor_service;
  return mapunc::dds::RunService<PredictorNode>(argc, argv, "mapunc-predictor", kUsage,
                                                LoadPredictorServiceConfig);
}
