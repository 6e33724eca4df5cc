# mapunc_viewer: the Foxglove WebSocket server (Boost.Beast, header-only from
# Debian's libboost-dev) and the foxglove.SceneUpdate drawing of maps and
# predictions. No DDS here: `mapunc view` (tools/cmd_view.cpp) feeds it.
find_package(Boost 1.74 REQUIRED)
file(GLOB SRCS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(mapunc_viewer ${SRCS})
target_include_directories(mapunc_viewer PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mapunc_viewer PUBLIC mapunc_common Boost::headers nlohmann_json::nlohmann_json
                      Threads::Threads)
