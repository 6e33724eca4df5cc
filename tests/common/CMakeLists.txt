file(GLOB SRCS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
if(SRCS)
  mapunc_add_test(common_tests SOURCES ${SRCS} LIBS mapunc_common ${OpenCV_LIBS})
endif()
