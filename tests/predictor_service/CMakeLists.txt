# Predictor service tests. DDS participants use configs/dds/localhost.xml and domain ids 40..49.
file(GLOB SRCS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
if(SRCS)
  mapunc_add_test(predictor_service_tests SOURCES ${SRCS} LIBS mapunc_predictor_service)
endif()
