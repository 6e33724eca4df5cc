file(GLOB SRCS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
if(SRCS)
  mapunc_add_test(prediction_tests SOURCES ${SRCS} test_maps.cpp LIBS mapunc_prediction)
endif()
