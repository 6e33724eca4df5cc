# mapunc_pipeline: a core library (no DDS headers) for `mapunc run`: child
# process supervision, run statistics (rates, latency), figures.
file(GLOB SRCS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(mapunc_pipeline ${SRCS})
target_include_directories(mapunc_pipeline PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mapunc_pipeline PUBLIC mapunc_common mapunc_drive
                      mapunc_viz ${OpenCV_LIBS} nlohmann_json::nlohmann_json)
