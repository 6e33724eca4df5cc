# mapunc_run: the pieces of `mapunc run` (tools/cmd_run.cpp parses the options
# and calls them): child processes, the drive of a run, service launch and
# supervision, the live recorder, config overrides, reading the recording
# back, run statistics, the summary and its printed report, the ablation,
# the evaluation subcommands, the figures, and `mapunc soak` (soak_*: plan,
# schedule, observer, supervisor, statistics, report, plots). Not a core library: the
# recorder and the supervision use the DDS layer; the statistics, the summary
# builder, the report and the figures include no DDS header.
file(GLOB SRCS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(mapunc_run ${SRCS})
target_include_directories(mapunc_run PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mapunc_run PUBLIC mapunc_common mapunc_drive mapunc_viz mapunc_recording
                      mapunc_prediction mapunc_predictor_service mapunc_dds mapunc_bridge yaml-cpp
                      ${OpenCV_LIBS} nlohmann_json::nlohmann_json)
