# The `mapunc` command-line tool. mapunc_tools holds every command (one file
# per subcommand, cmd_*.cpp, registering itself with RegisterCommand) and the
# helpers they share, so command logic is unit-tested in-process
# (tests/tools); the executable is the dispatcher, mapunc_main.cpp.
#
# An OBJECT library: each command is reached only through its static
# RegisterCommand object, which a static archive would drop (nothing refers
# to it); object files are always linked whole.
file(GLOB MAPUNC_TOOLS_SRCS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM MAPUNC_TOOLS_SRCS ${CMAKE_CURRENT_SOURCE_DIR}/mapunc_main.cpp)
add_library(mapunc_tools OBJECT ${MAPUNC_TOOLS_SRCS})
target_include_directories(mapunc_tools PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mapunc_tools PUBLIC mapunc_common mapunc_dds mapunc_drive mapunc_synth
                      mapunc_mapping mapunc_prediction mapunc_metrics mapunc_recording mapunc_run
                      mapunc_viz mapunc_predictor_service mapunc_bridge mapunc_viewer)

add_executable(mapunc mapunc_main.cpp)
target_link_libraries(mapunc PRIVATE mapunc_tools)
install(TARGETS mapunc RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
