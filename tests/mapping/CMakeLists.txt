file(GLOB SRCS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
if(SRCS)
  mapunc_add_test(mapping_tests SOURCES ${SRCS} LIBS mapunc_mapping)
endif()
