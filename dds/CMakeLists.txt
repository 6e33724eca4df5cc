# The one DDS layer: generated IDL types, participant/reader/writer wrappers,
# topic registry, and adapters between IDL types and core types.
find_program(FASTDDSGEN fastddsgen REQUIRED)
set(MAPUNC_IDLS common camera state map prediction health)
set(GEN_DIR ${CMAKE_BINARY_DIR}/generated/mapunc_msgs)
file(MAKE_DIRECTORY ${GEN_DIR})
set(GEN_SRCS)
set(IDL_FILES)
foreach(idl ${MAPUNC_IDLS})
  set(f ${PROJECT_SOURCE_DIR}/idl/mapunc_${idl}.idl)
  list(APPEND IDL_FILES ${f})
  list(APPEND GEN_SRCS ${GEN_DIR}/mapunc_${idl}.cxx ${GEN_DIR}/mapunc_${idl}PubSubTypes.cxx)
endforeach()
add_custom_command(
  OUTPUT ${GEN_SRCS}
  COMMAND ${FASTDDSGEN} -replace -d ${GEN_DIR} -I ${PROJECT_SOURCE_DIR}/idl ${IDL_FILES}
  DEPENDS ${IDL_FILES}
  COMMENT "fastddsgen: generating mapunc message types"
  VERBATIM)

add_library(mapunc_msgs ${GEN_SRCS})
target_include_directories(mapunc_msgs PUBLIC ${GEN_DIR})
target_link_libraries(mapunc_msgs PUBLIC fastcdr fastrtps)
target_compile_options(mapunc_msgs PRIVATE -w)  # generated code

file(GLOB MAPUNC_DDS_SRCS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(mapunc_dds ${MAPUNC_DDS_SRCS})
target_include_directories(mapunc_dds PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mapunc_dds PUBLIC mapunc_msgs mapunc_common)
# dds/bag_io.cpp records topics into recording/bag.hpp bags.
target_link_libraries(mapunc_dds PUBLIC mapunc_recording)
