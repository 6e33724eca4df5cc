# Unit tests of the pipeline library.
mapunc_add_test(pipeline_tests SOURCES child_process_test.cpp run_stats_test.cpp
                LIBS mapunc_pipeline)
# The whole pipeline over DDS (`mapunc run` on a short generated drive).
file(GLOB RUN_SRCS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/mapunc_run_test.cpp)
if(RUN_SRCS)
  mapunc_add_test(pipeline_run_tests SOURCES ${RUN_SRCS} LIBS mapunc_recording mapunc_dds
                  nlohmann_json::nlohmann_json)
endif()
