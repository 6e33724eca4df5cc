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

# The IDL text of every idl/ file, self-contained, for MCAP and Foxglove
# WebSocket schemas (dds/idl_schemas.cpp includes it).
set(IDL_TEXT_HEADER ${CMAKE_BINARY_DIR}/generated/idl_text/mapunc_idl_text.hpp)
add_custom_command(
  OUTPUT ${IDL_TEXT_HEADER}
  COMMAND ${CMAKE_COMMAND} -DIDL_DIR=${PROJECT_SOURCE_DIR}/idl "-DIDL_NAMES=${MAPUNC_IDLS}"
          -DOUT=${IDL_TEXT_HEADER} -P ${PROJECT_SOURCE_DIR}/cmake/FlattenIdl.cmake
  DEPENDS ${IDL_FILES} ${PROJECT_SOURCE_DIR}/cmake/FlattenIdl.cmake
  COMMENT "flattening idl/ into schema texts"
  VERBATIM)
add_custom_target(mapunc_idl_text DEPENDS ${IDL_TEXT_HEADER})
add_dependencies(mapunc_dds mapunc_idl_text)
target_include_directories(mapunc_dds PRIVATE ${CMAKE_BINARY_DIR}/generated/idl_text)
