file(GLOB SRCS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
list(FILTER SRCS EXCLUDE REGEX "(secure_pipeline|two_hosts)_test\\.cpp$")
if(SRCS)
  mapunc_add_test(deploy_tests SOURCES ${SRCS} LIBS mapunc_common)
endif()
# The pipeline as processes on the deploy profiles (plain and DDS Security),
# domain ids 66..69 (66 secured, 67 plain, 68-69 two hosts; see tests/dds).
mapunc_add_test(deploy_pipeline_tests SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/secure_pipeline_test.cpp
                LIBS mapunc_dds mapunc_recording mapunc_run nlohmann_json::nlohmann_json)
add_dependencies(deploy_pipeline_tests mapunc mapunc-bridge mapunc-mapper mapunc-predictor)
# Two hosts: network namespaces joined by a veth pair (root required; the
# tests fail, saying so, without it).
add_executable(camera_link_probe camera_link_probe.cpp)
target_include_directories(camera_link_probe PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(camera_link_probe PRIVATE mapunc_dds)
mapunc_add_test(deploy_two_hosts_tests SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/two_hosts_test.cpp
                LIBS mapunc_dds mapunc_recording mapunc_run nlohmann_json::nlohmann_json)
add_dependencies(deploy_two_hosts_tests camera_link_probe mapunc mapunc-bridge mapunc-mapper
                 mapunc-predictor)
