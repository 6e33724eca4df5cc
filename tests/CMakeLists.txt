# Tests mirror the source tree: tests/<module>/<file>_test.cpp.
include(GoogleTest)

# mapunc_add_test(NAME SOURCES... LIBS ...): one gtest binary, each TEST a ctest entry.
function(mapunc_add_test name)
  # LOCK: a ctest resource lock; tests of one binary that share a DDS domain
  # id take it so `ctest -j` never runs two of them at once.
  cmake_parse_arguments(T "" "LOCK" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE MAPUNC_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                             MAPUNC_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
  if(T_LOCK)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600 RESOURCE_LOCK ${T_LOCK})
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
  endif()
endfunction()

foreach(sub common dds drive synth mapping prediction metrics viz recording bridge mapper_service predictor_service tools deploy run ros2 fuzz)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${sub}/CMakeLists.txt)
    add_subdirectory(${sub})
  endif()
endforeach()

# Core libraries include nothing of DDS (the CMake check covers linking).
add_test(NAME layering.core_libraries_include_no_dds
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/layering_test.sh ${PROJECT_SOURCE_DIR})
