# Bridge tests: the replay library in-process, and loopback runs of
# mapunc-bridge against a subscriber process (domain ids 20..29).
add_executable(bridge_loopback_subscriber loopback_subscriber.cpp)
target_include_directories(bridge_loopback_subscriber PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(bridge_loopback_subscriber PRIVATE mapunc_dds nlohmann_json::nlohmann_json)

file(GLOB SRCS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
if(SRCS)
  mapunc_add_test(bridge_tests SOURCES ${SRCS} ${PROJECT_SOURCE_DIR}/tests/drive/nuscenes_fixture.cpp
                  LIBS mapunc_bridge)
  add_dependencies(bridge_tests bridge_loopback_subscriber mapunc-bridge)
endif()
