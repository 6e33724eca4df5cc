file(GLOB SRCS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
if(SRCS AND TARGET mapunc_viz)
  mapunc_add_test(viz_tests SOURCES ${SRCS} LIBS mapunc_viz)
endif()
