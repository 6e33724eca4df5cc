# The `mapunc` command-line tool: one file per subcommand (cmd_*.cpp).
file(GLOB MAPUNC_CMD_SRCS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cmd_*.cpp)
add_executable(mapunc mapunc_main.cpp ${MAPUNC_CMD_SRCS})
target_include_directories(mapunc PRIVATE ${PROJECT_SOURCE_DIR})
# Each module adds the libraries its commands need with
#   target_link_libraries(mapunc PRIVATE <lib>)
# in its own CMakeLists (mapunc is defined before them? no: tools comes late),
# so they are listed here.
target_link_libraries(mapunc PRIVATE mapunc_common)
foreach(lib mapunc_dds mapunc_drive mapunc_synth mapunc_mapping mapunc_prediction mapunc_metrics
            mapunc_recording mapunc_pipeline mapunc_viz mapunc_predictor_service)
  if(TARGET ${lib})
    target_link_libraries(mapunc PRIVATE ${lib})
  endif()
endforeach()
install(TARGETS mapunc RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
