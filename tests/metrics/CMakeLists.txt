# Pure metric tests (the `mapunc eval` command is tested in tests/tools).
file(GLOB SRCS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
if(SRCS AND TARGET mapunc_metrics)
  mapunc_add_test(metrics_tests SOURCES ${SRCS} LIBS mapunc_metrics)
endif()
