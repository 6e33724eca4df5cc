# DDS layer tests. Every participant uses configs/dds/localhost.xml and a
# domain id in 10..19; tests that run in parallel never share a topic on one
# domain (10, 14: in-process; 11-13, 19: map processes; 15, 16, 18: topic
# tools; 17: health); 142: the ros2 naming (tests/deploy's cross-vendor test
# has 140-141).
add_executable(test_map_writer test_map_writer.cpp)
target_include_directories(test_map_writer PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(test_map_writer PRIVATE mapunc_dds)

# The registry test parses the XML profile files itself.
find_library(MAPUNC_TINYXML2_LIB tinyxml2 REQUIRED)

set(DDS_TEST_SRCS
    adapters_bounds_test.cpp
    adapters_test.cpp
    bag_io_test.cpp
    cdr_codec_test.cpp
    health_reporter_test.cpp
    msg_text_test.cpp
    participant_test.cpp
    rejection_reason_test.cpp
    security_documents_test.cpp
    shm_cleanup_test.cpp
    topic_naming_test.cpp
    topic_registry_test.cpp
    two_process_test.cpp)
list(TRANSFORM DDS_TEST_SRCS PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/)
mapunc_add_test(dds_tests SOURCES ${DDS_TEST_SRCS} LIBS mapunc_dds mapunc_recording
                ${MAPUNC_TINYXML2_LIB})
add_dependencies(dds_tests test_map_writer)

# DDS Security (configs/dds/localhost-secure.xml, identities from
# `mapunc security init`): domain ids 60..69 (60: no certificate, 61: forged
# health, 62: no permission / forged permissions, 63: expired certificate, 65:
# profile mismatches; 64: tests/predictor_service, 66-69: tests/deploy
# pipeline one host and two hosts). Its own binary: a process loads one
# profiles file, and every in-process participant here is a secured one; the
# outsiders are separate processes (`mapunc topic`, security_forger).
add_executable(security_forger security_forger.cpp)
target_include_directories(security_forger PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(security_forger PRIVATE mapunc_dds)
mapunc_add_test(dds_security_tests SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/security_loopback_test.cpp
                LIBS mapunc_dds)
add_dependencies(dds_security_tests security_forger mapunc)

# MCAP recordings decoded by Foxglove's own npm libraries under node (the
# foxglove_npm fixture installs them): domain id 182.
mapunc_add_test(dds_foxglove_tests SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/mcap_recording_test.cpp
                LIBS mapunc_dds nlohmann_json::nlohmann_json
                PROPERTIES FIXTURES_REQUIRED foxglove_npm)
