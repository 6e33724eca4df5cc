# Tests of the mapunc command and its pieces (tools/): in-process through the
# mapunc_tools library where the logic allows, else the built `mapunc` (and,
# for `mapunc run`, the three services) run as child processes. The build
# dependencies below make sure they exist: a test never skips for them.
# DDS domain ids 50..59 (52: record, 55-56: run; topic: 15, 16, 18; soak: 120, 121).
file(GLOB SRCS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
mapunc_add_test(tools_tests SOURCES ${SRCS} ${PROJECT_SOURCE_DIR}/tests/drive/nuscenes_fixture.cpp
                LIBS mapunc_tools nlohmann_json::nlohmann_json)
add_dependencies(tools_tests mapunc mapunc-bridge mapunc-mapper mapunc-predictor)
