# Tests of the mapunc command and its pieces (tools/): in-process where the
# logic is a library, else the built `mapunc` run as a child process (the
# build dependency below makes sure it exists: a test never skips for it).
file(GLOB SRCS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
mapunc_add_test(tools_tests SOURCES ${SRCS} ${PROJECT_SOURCE_DIR}/tests/drive/nuscenes_fixture.cpp
                LIBS mapunc_predictor_service mapunc_recording mapunc_dds mapunc_drive
                mapunc_pipeline nlohmann_json::nlohmann_json)
add_dependencies(tools_tests mapunc)
