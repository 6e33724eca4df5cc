# mapunc_metrics: a core library (no DDS headers, no I/O): the evaluation protocols as pure
# functions and accumulators. Every .cpp here is part of it.
file(GLOB SRCS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(SRCS)
  add_library(mapunc_metrics ${SRCS})
  target_include_directories(mapunc_metrics PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(mapunc_metrics PUBLIC mapunc_common nlohmann_json::nlohmann_json)
else()
  add_library(mapunc_metrics INTERFACE)
  target_link_libraries(mapunc_metrics INTERFACE mapunc_common)
endif()
