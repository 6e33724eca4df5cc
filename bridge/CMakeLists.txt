# bridge: the replay library (mapunc_bridge) and the mapunc-bridge service.
file(GLOB BRIDGE_SRCS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM BRIDGE_SRCS ${CMAKE_CURRENT_SOURCE_DIR}/mapunc_bridge_main.cpp)
add_library(mapunc_bridge ${BRIDGE_SRCS})
target_include_directories(mapunc_bridge PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mapunc_bridge PUBLIC mapunc_drive mapunc_dds nlohmann_json::nlohmann_json)

add_executable(mapunc-bridge mapunc_bridge_main.cpp)
target_link_libraries(mapunc-bridge PRIVATE mapunc_bridge)
install(TARGETS mapunc-bridge RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
