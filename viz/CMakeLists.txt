# mapunc_viz: a core library (no DDS headers): bird's-eye-view figures of maps with their
# uncertainty and of predicted trajectories. Every .cpp here is part of it.
file(GLOB SRCS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(SRCS)
  add_library(mapunc_viz ${SRCS})
  target_include_directories(mapunc_viz PUBLIC ${PROJECT_SOURCE_DIR} ${OpenCV_INCLUDE_DIRS})
  target_link_libraries(mapunc_viz PUBLIC mapunc_common ${OpenCV_LIBS})
else()
  add_library(mapunc_viz INTERFACE)
  target_link_libraries(mapunc_viz INTERFACE mapunc_common)
endif()
