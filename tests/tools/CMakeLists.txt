# Tests of the mapunc command and its pieces (tools/): in-process through the
# mapunc_tools library where the logic allows, else the built `mapunc` (and,
# for `mapunc run`, the three services) run as child processes. The build
# dependencies below make sure they exist: a test never skips for them.
# DDS domain ids 50..59 (52: record, 55-56: run; topic: 15, 16, 18, 21; 130: record killed; 133: pub-bad;
# bag: 180, 181; soak: 120, 121).
file(GLOB SRCS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
list(REMOVE_ITEM SRCS ${CMAKE_CURRENT_SOURCE_DIR}/cmd_bag_test.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/cmd_view_test.cpp)
mapunc_add_test(tools_tests SOURCES ${SRCS} ${PROJECT_SOURCE_DIR}/tests/drive/nuscenes_fixture.cpp
                LIBS mapunc_tools nlohmann_json::nlohmann_json)
add_dependencies(tools_tests mapunc mapunc-bridge mapunc-mapper mapunc-predictor)

# `mapunc bag` and the recordings of `mapunc run` read by Foxglove's own npm
# libraries: one `mapunc run` (domain 180) made by a fixture that needs the
# npm packages (foxglove_npm), then the tests on its files (play: domain 181;
# `mapunc view` to a Foxglove WebSocket client: 183).
set(BAG_RUN_DIR ${CMAKE_BINARY_DIR}/test_runs/bag)
add_test(NAME bag.mapunc_run_recording
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/make_run_recording.sh ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}
                 ${BAG_RUN_DIR} 180)
set_tests_properties(bag.mapunc_run_recording PROPERTIES FIXTURES_SETUP bag_run_recording
                     FIXTURES_REQUIRED foxglove_npm TIMEOUT 600)
mapunc_add_test(bag_tests SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/cmd_bag_test.cpp
                ${CMAKE_CURRENT_SOURCE_DIR}/cmd_view_test.cpp
                LIBS mapunc_tools nlohmann_json::nlohmann_json
                PROPERTIES FIXTURES_REQUIRED bag_run_recording)
target_compile_definitions(bag_tests PRIVATE MAPUNC_BAG_RUN_DIR="${BAG_RUN_DIR}")
add_dependencies(bag_tests mapunc mapunc-bridge mapunc-mapper mapunc-predictor)
