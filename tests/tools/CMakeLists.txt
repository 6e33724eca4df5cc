# Tests of the mapunc command's own pieces (tools/).
file(GLOB SRCS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
if(SRCS)
  mapunc_add_test(tools_tests SOURCES ${SRCS} LIBS mapunc_predictor_service mapunc_recording
                  mapunc_dds)
endif()
