# bench: its targets are defined here.

# Predictor: one prediction cycle for 16/64/256 agents (bench_predictor --json OUT).
if(TARGET mapunc_prediction)
  add_executable(bench_predictor bench_predictor.cpp)
  target_link_libraries(bench_predictor PRIVATE mapunc_prediction nlohmann_json::nlohmann_json)
endif()

# Mapper: one six-camera 1600x900 JPEG set, decode vs full mapper (bench_mapper --json OUT).
if(TARGET mapunc_mapping)
  # The drive's camera sets as `mapunc map` builds them (tools/drive_camera_set.*).
  add_executable(bench_mapper bench_mapper.cpp ${PROJECT_SOURCE_DIR}/tools/drive_camera_set.cpp)
  target_link_libraries(bench_mapper PRIVATE mapunc_mapping mapunc_drive nlohmann_json::nlohmann_json)
endif()

# Drive generator: stage timings and generation time per keyframe (bench_synth --help).
if(TARGET mapunc_synth)
  add_executable(bench_synth bench_synth.cpp)
  target_link_libraries(bench_synth PRIVATE mapunc_synth mapunc_common)
endif()

# Recorded drives: table load, 10 Hz resampling, GT map per tick, image reads (bench_drive --help).
if(TARGET mapunc_bridge)
  add_executable(bench_drive bench_drive.cpp)
  target_link_libraries(bench_drive PRIVATE mapunc_bridge nlohmann_json::nlohmann_json)
endif()
