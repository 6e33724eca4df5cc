# Pure metric tests, and (separately) the `mapunc eval` / `mapunc viz` commands end to end on
# the hand-made nuScenes fixture of tests/drive.
file(GLOB SRCS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
list(FILTER SRCS EXCLUDE REGEX "_command_test\\.cpp$")
if(SRCS AND TARGET mapunc_metrics)
  mapunc_add_test(metrics_tests SOURCES ${SRCS} LIBS mapunc_metrics)
endif()
file(GLOB CMD_SRCS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_command_test.cpp)
if(CMD_SRCS AND TARGET mapunc_dds AND TARGET mapunc_drive)
  mapunc_add_test(metrics_command_tests
                  SOURCES ${CMD_SRCS} ${PROJECT_SOURCE_DIR}/tests/drive/nuscenes_fixture.cpp
                  LIBS mapunc_drive mapunc_dds nlohmann_json::nlohmann_json)
  target_include_directories(metrics_command_tests PRIVATE ${PROJECT_SOURCE_DIR})
  add_dependencies(metrics_command_tests mapunc)
endif()
