# Mapper service tests. DDS participants use configs/dds/localhost.xml and domain ids 30..39;
# the bad-input tests (one per case, their own binary) share domain 131 under a lock.
file(GLOB SRCS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
list(FILTER SRCS EXCLUDE REGEX "_bad_input_test\\.cpp$")
if(SRCS)
  mapunc_add_test(mapper_service_tests SOURCES ${SRCS} LIBS mapunc_mapper_service)
endif()
mapunc_add_test(mapper_bad_input_tests
                SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/mapper_bad_input_test.cpp
                LIBS mapunc_mapper_service LOCK mapunc_dds_domain_131)
