cmake_minimum_required(VERSION 3.22)
project(mapunc VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

add_compile_options(-Wall -Wextra -Wno-unused-parameter)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs videoio)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(fastcdr REQUIRED)
find_package(fastrtps REQUIRED)
find_package(SQLite3 REQUIRED)
find_package(Threads REQUIRED)
find_package(GTest REQUIRED)
find_package(benchmark REQUIRED)

include(GNUInstallDirs)
enable_testing()

# Core libraries (no DDS).
add_subdirectory(common)
add_subdirectory(drive)
add_subdirectory(synth)
add_subdirectory(mapping)
add_subdirectory(prediction)
add_subdirectory(metrics)
add_subdirectory(viz)
add_subdirectory(recording)
# The one DDS layer (owns generated IDL code).
add_subdirectory(dds)
# Services and tools.
add_subdirectory(bridge)
add_subdirectory(mapper_service)
add_subdirectory(predictor_service)
# The pieces of `mapunc run` (uses the DDS layer).
add_subdirectory(viewer)
add_subdirectory(run)
add_subdirectory(tools)
add_subdirectory(bench)
option(MAPUNC_FUZZ "Build the libFuzzer targets (clang; scripts/fuzz)" OFF)
set(MAPUNC_FUZZ_TARGETS cdr_decode adapters jpeg config_yaml nuscenes_table)
add_subdirectory(fuzz)
add_subdirectory(tests)
add_subdirectory(deploy)

# Core libraries link nothing of DDS (fails the configure otherwise).
include(cmake/CheckLayering.cmake)
mapunc_check_layering()
