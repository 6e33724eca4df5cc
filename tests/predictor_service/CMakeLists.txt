# Predictor service tests. DDS participants use configs/dds/localhost.xml and domain ids 40..49;
# the DDS Security test (its own binary: configs/dds/localhost-secure.xml) uses 64; the bad-input
# tests (one per case, their own binary) share domain 132 under a lock.
file(GLOB SRCS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
list(FILTER SRCS EXCLUDE REGEX "_security_test\\.cpp$|_bad_input_test\\.cpp$")
if(SRCS)
  mapunc_add_test(predictor_service_tests SOURCES ${SRCS} LIBS mapunc_predictor_service)
endif()
mapunc_add_test(predictor_service_security_tests
                SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/predictor_node_security_test.cpp
                LIBS mapunc_predictor_service)
add_dependencies(predictor_service_security_tests security_forger mapunc)
mapunc_add_test(predictor_bad_input_tests
                SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/predictor_bad_input_test.cpp
                LIBS mapunc_predictor_service LOCK mapunc_dds_domain_132)
