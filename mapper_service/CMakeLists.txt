# mapper_service: the mapper's DDS node (library) and the thin mapunc-mapper executable.
add_library(mapunc_mapper_service
  service_options.cpp
  camera_set_assembler.cpp
  image_checks.cpp
  rig_change.cpp
  tracked_objects.cpp
  mapper_node.cpp
)
target_include_directories(mapunc_mapper_service PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mapunc_mapper_service PUBLIC mapunc_mapping mapunc_dds)

add_executable(mapunc-mapper mapper_main.cpp)
target_link_libraries(mapunc-mapper PRIVATE mapunc_mapper_service)
install(TARGETS mapunc-mapper RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
