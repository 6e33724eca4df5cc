# Mapper service tests. DDS participants use configs/dds/localhost.xml and domain ids 30..39.
file(GLOB SRCS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
if(SRCS)
  mapunc_add_test(mapper_service_tests SOURCES ${SRCS} LIBS mapunc_mapper_service)
endif()
