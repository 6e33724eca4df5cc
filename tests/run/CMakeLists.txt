# Unit tests of the run library (run/), in-process: no service is started
# (the whole `mapunc run` is tests/tools/cmd_run_test.cpp). No test here opens
# a DDS participant.
file(GLOB SRCS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
mapunc_add_test(run_tests SOURCES ${SRCS} ${PROJECT_SOURCE_DIR}/tests/drive/nuscenes_fixture.cpp
                LIBS mapunc_run mapunc_bridge)
