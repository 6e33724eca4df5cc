file(GLOB SRCS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
list(FILTER SRCS EXCLUDE REGEX "(secure_pipeline|two_hosts|cyclone_interop)_test\\.cpp$")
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
# Cross-vendor: an Eclipse Cyclone DDS reader compiled from idl/ by Cyclone's
# idlc at build time (generated C in build/generated/cyclone_msgs, never
# committed) reads the services' map and predictions in both namings
# (domain ids 140..149: 140 native, 141 ros2).
enable_language(C)
find_package(CycloneDDS REQUIRED)
find_program(CYCLONE_IDLC idlc REQUIRED)
set(CYCLONE_GEN_DIR ${CMAKE_BINARY_DIR}/generated/cyclone_msgs)
file(MAKE_DIRECTORY ${CYCLONE_GEN_DIR})
set(CYCLONE_GEN_SRCS)
foreach(idl common state map prediction)
  set(f ${PROJECT_SOURCE_DIR}/idl/mapunc_${idl}.idl)
  add_custom_command(
    OUTPUT ${CYCLONE_GEN_DIR}/mapunc_${idl}.c ${CYCLONE_GEN_DIR}/mapunc_${idl}.h
    COMMAND ${CYCLONE_IDLC} -I ${PROJECT_SOURCE_DIR}/idl -o ${CYCLONE_GEN_DIR} ${f}
    DEPENDS ${f}
    COMMENT "idlc: Cyclone DDS C types of mapunc_${idl}.idl"
    VERBATIM)
  list(APPEND CYCLONE_GEN_SRCS ${CYCLONE_GEN_DIR}/mapunc_${idl}.c)
endforeach()
add_executable(cyclone_reader cyclone/cyclone_reader.c ${CYCLONE_GEN_SRCS})
target_include_directories(cyclone_reader PRIVATE ${CYCLONE_GEN_DIR})
target_link_libraries(cyclone_reader PRIVATE CycloneDDS::ddsc m)
set_target_properties(cyclone_reader PROPERTIES C_STANDARD 11)
target_compile_definitions(cyclone_reader PRIVATE _POSIX_C_SOURCE=200809L)
mapunc_add_test(deploy_cyclone_interop_tests
                SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/cyclone_interop_test.cpp
                LIBS mapunc_dds mapunc_recording mapunc_run nlohmann_json::nlohmann_json)
target_compile_definitions(deploy_cyclone_interop_tests
                           PRIVATE MAPUNC_CYCLONE_CONFIG="${CMAKE_CURRENT_SOURCE_DIR}/cyclone/loopback.xml")
add_dependencies(deploy_cyclone_interop_tests cyclone_reader mapunc mapunc-bridge mapunc-mapper
                 mapunc-predictor)
