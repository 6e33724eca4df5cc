file(GLOB SRCS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
if(SRCS)
  mapunc_add_test(deploy_tests SOURCES ${SRCS} LIBS mapunc_common)
endif()
