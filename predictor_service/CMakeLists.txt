# predictor_service: the predictor's DDS node (library) and the thin mapunc-predictor executable.
add_library(mapunc_predictor_service
  service_options.cpp
  agent_bound.cpp
  predictor_node.cpp
)
target_include_directories(mapunc_predictor_service PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mapunc_predictor_service PUBLIC mapunc_prediction mapunc_dds)

add_executable(mapunc-predictor predictor_main.cpp)
target_link_libraries(mapunc-predictor PRIVATE mapunc_predictor_service)
install(TARGETS mapunc-predictor RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
