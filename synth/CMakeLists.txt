# mapunc_synth: a core library (no DDS headers). Every .cpp here is part of it.
file(GLOB SRCS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(SRCS)
  add_library(mapunc_synth ${SRCS})
else()
  add_library(mapunc_synth INTERFACE)
endif()
if(SRCS)
  target_include_directories(mapunc_synth PUBLIC ${PROJECT_SOURCE_DIR} ${OpenCV_INCLUDE_DIRS})
  find_package(JPEG REQUIRED)  # libjpeg-turbo, the library OpenCV encodes with
  target_link_libraries(mapunc_synth PUBLIC mapunc_drive mapunc_common ${OpenCV_LIBS} nlohmann_json::nlohmann_json)
  target_link_libraries(mapunc_synth PRIVATE JPEG::JPEG)
else()
  target_link_libraries(mapunc_synth INTERFACE mapunc_common)
endif()
if(SRCS)
  # The renderer's per-pixel integer loops want the vectoriser (-O3); no FP
  # contraction anywhere, so a target with FMA computes the same bits.
  set_source_files_properties(
    ${CMAKE_CURRENT_SOURCE_DIR}/renderer.cpp ${CMAKE_CURRENT_SOURCE_DIR}/ground_warp.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/camera_layers.cpp ${CMAKE_CURRENT_SOURCE_DIR}/sensor_effects.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/solids.cpp ${CMAKE_CURRENT_SOURCE_DIR}/render_style.cpp
    PROPERTIES COMPILE_OPTIONS "-O3")
  target_compile_options(mapunc_synth PRIVATE -ffp-contract=off)
endif()
