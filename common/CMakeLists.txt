add_library(mapunc_common
  config_reader.cpp
  log.cpp
  args.cpp
  sd_notify.cpp
  nuscenes_rig.cpp
  jpeg_header.cpp
  bad_samples.cpp
  repo_files.cpp
)
target_include_directories(mapunc_common PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mapunc_common PUBLIC Eigen3::Eigen yaml-cpp Threads::Threads)
# The version --version prints; only args.cpp is rebuilt when it changes.
set_source_files_properties(args.cpp PROPERTIES COMPILE_DEFINITIONS
                            MAPUNC_VERSION="${PROJECT_VERSION}")
