# Tests mirror the source tree: tests/<module>/<file>_test.cpp.
include(GoogleTest)

# Foxglove's own readers (npm, pinned in tests/recording/node/package-lock.json)
# for the third-party-compatibility tests, installed into the build tree by
# this fixture; tests that run them declare FIXTURES_REQUIRED foxglove_npm.
set(MAPUNC_NODE_DIR ${CMAKE_BINARY_DIR}/node)
add_test(NAME foxglove.npm_ci COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/recording/node/install.sh
                                      ${MAPUNC_NODE_DIR})
set_tests_properties(foxglove.npm_ci PROPERTIES FIXTURES_SETUP foxglove_npm TIMEOUT 600)

# mapunc_add_test(NAME SOURCES... LIBS ... [PROPERTIES ...]): one gtest binary,
# each TEST a ctest entry (PROPERTIES: extra ctest properties of every entry).
function(mapunc_add_test name)
  # LOCK: a ctest resource lock; tests of one binary that share a DDS domain
  # id take it so `ctest -j` never runs two of them at once.
  cmake_parse_arguments(T "" "LOCK" "SOURCES;LIBS;PROPERTIES" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE MAPUNC_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                             MAPUNC_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}"
                                             MAPUNC_NODE_DIR="${MAPUNC_NODE_DIR}")
  if(T_LOCK)
    list(APPEND T_PROPERTIES RESOURCE_LOCK ${T_LOCK})
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600 ${T_PROPERTIES})
endfunction()

foreach(sub common dds drive synth mapping prediction metrics viz recording bridge mapper_service predictor_service tools deploy run ros2 fuzz)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${sub}/CMakeLists.txt)
    add_subdirectory(${sub})
  endif()
endforeach()

# Core libraries include nothing of DDS (the CMake check covers linking).
add_test(NAME layering.core_libraries_include_no_dds
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/layering_test.sh ${PROJECT_SOURCE_DIR})
