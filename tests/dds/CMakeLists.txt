# DDS layer tests. Every participant uses configs/dds/localhost.xml and a
# domain id of its own in 10..19.
add_executable(test_map_writer test_map_writer.cpp)
target_include_directories(test_map_writer PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(test_map_writer PRIVATE mapunc_dds)

# The registry test parses the XML profile files itself.
find_library(MAPUNC_TINYXML2_LIB tinyxml2 REQUIRED)

file(GLOB SRCS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
if(SRCS)
  mapunc_add_test(dds_tests SOURCES ${SRCS} LIBS mapunc_dds ${MAPUNC_TINYXML2_LIB})
  add_dependencies(dds_tests test_map_writer)
endif()
